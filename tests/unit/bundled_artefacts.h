// The bundled artefacts (data/) as the programs load them — knowledge base, CoMoT policy, boid source
// statistics and every platform's presets — loaded once per test binary.
#pragma once

#include <vector>

#include "data/bundled_data.h"
#include "engine/boids/boid_simulator.h"
#include "engine/platform/presets.h"
#include "engine/recognition/knowledge_base.h"
#include "engine/transfer/source_statistics.h"
#include "engine/tuning/comot_policy.h"

namespace comot {

struct BundledArtefacts {
  KnowledgeBase kb = *KnowledgeBase::FromJson(embedded::KnowledgeBaseJson());
  ComotPolicy policy = *ComotPolicy::FromJson(embedded::PolicyJson(), kb, BoidPlatform());
  SourceStatistics source = *SourceStatistics::FromJson(embedded::SourceStatisticsJson());
  std::vector<Preset> presets = *ParsePresets(embedded::PresetsJson());
};

inline const BundledArtefacts& Bundled() {
  static const BundledArtefacts artefacts;
  return artefacts;
}

}  // namespace comot
