// Generator of the labelled boid data set the knowledge base is trained on: seeded, parallel,
// class-balanced, split into train and test by configuration (so no configuration is on both sides).
#pragma once

#include <cstdint>
#include <functional>

#include "engine/boids/boid_simulator.h"
#include "engine/common/status.h"
#include "engine/platform/platform_description.h"
#include "engine/recognition/labelled_dataset.h"
#include "engine/recognition/rater.h"

namespace comot {

struct DatasetSpec {
  uint64_t seed = 20230316;
  // Balanced agent-rows wanted over train and test together (the paper's set had 4,803,200).
  int64_t target_rows = 4'000'000;
  BoidArena arena{};
  PlatformDescription platform = BoidPlatform();
  RaterConfig rater{};
  int ticks_per_window = 10;
  // Each configuration contributes windows starting at uniform random ticks in [0, max_start_tick],
  // so the set holds swarms that are still forming as well as settled ones.
  int windows_per_configuration = 2;
  int max_start_tick = 600;
  double structured_biased_share = 0.5;
  double test_share = 0.2;
  int threads = 0;  // 0: one per core
};

struct GeneratedDataset {
  LabelledDataset train;
  LabelledDataset test;
  int64_t configurations_simulated = 0;
  int64_t windows_structured = 0;    // before balancing
  int64_t windows_unstructured = 0;  // before balancing
};

// Called after each batch with the balanced rows available so far and the target.
using DatasetProgress = std::function<void(int64_t rows, int64_t target_rows)>;

Result<GeneratedDataset> GenerateDataset(const DatasetSpec& spec, const DatasetProgress& progress = {});

// Simulates one configuration and records its labelled windows (used by the generator and tests).
LabelledDataset SimulateConfiguration(const DatasetSpec& spec, const SwarmParams& params,
                                      uint64_t seed);

}  // namespace comot
