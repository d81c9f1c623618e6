// ServerArtefacts: everything the server's science runs on, loaded and checked once at start — the
// knowledge base (the reward), the CoMoT policy trained on it, the boid source statistics every
// transfer library is built against, the presets and the robot platforms' descriptions. They come
// from a data directory when one is given (an operator trying a retrained policy) and otherwise from
// the copies compiled into the binary, so comotd runs from anywhere.
//
// Loading validates each artefact fully and cross-checks them (the policy must be the one trained on
// this knowledge base, presets must lie within their platform's bounds), and a failure names the file,
// so a bad deployment stops at start rather than at the first request. The texts are kept with their
// hashes so the store can record exactly which artefacts produced its results.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/common/status.h"
#include "engine/platform/platform_description.h"
#include "engine/platform/presets.h"
#include "engine/recognition/knowledge_base.h"
#include "engine/transfer/source_statistics.h"
#include "engine/tuning/comot_policy.h"
#include "storage/records.h"
#include "storage/store.h"

namespace comot {

// The file names in a data directory, which are also the artefacts' names in the store.
inline constexpr std::string_view kKnowledgeBaseFile = "knowledge_base.json";
inline constexpr std::string_view kPolicyFile = "comot_policy.json";
inline constexpr std::string_view kSourceStatisticsFile = "source_statistics.json";
inline constexpr std::string_view kPresetsFile = "presets.json";
inline constexpr std::string_view kPlatformsFile = "platforms.json";

struct ServerArtefacts {
  KnowledgeBase knowledge_base;
  ComotPolicy policy;
  SourceStatistics source_statistics;
  std::string source_statistics_id;  // source_statistics.Id(), computed once
  std::vector<Preset> presets;
  std::vector<PlatformDescription> platforms;  // the robot platforms seeded on first start
  std::vector<ArtefactRecord> records;         // name, FNV-1a hash and text of each file as loaded

  // From `data_dir` (all five files must be there) or, without one, the embedded copies.
  static Result<ServerArtefacts> Load(const std::optional<std::filesystem::path>& data_dir);

  // The presets of one platform, ordered by name (the JSON parser sorts keys).
  std::vector<Preset> PresetsOf(std::string_view platform) const;
  // The text of a loaded file (one of the names above).
  const std::string& TextOf(std::string_view file) const;
};

// Records every artefact in the store's artefacts table (unchanged ones are left as they are).
Status RecordArtefacts(const ServerArtefacts& artefacts, Store& store);

}  // namespace comot
