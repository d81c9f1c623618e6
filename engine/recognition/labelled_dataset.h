// LabelledDataset: agent-rows of the 12 raw features grouped into labelled windows.
//
// A window is `ticks_per_window` consecutive frames of one swarm (one configuration), every agent of
// every frame being one row; all rows of a window carry the window's label. Generated data keeps the
// configuration of every window so train and test can be split by configuration; imported UCI data
// has one frame per window and no configurations.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/features/temporal_features.h"
#include "engine/platform/swarm_params.h"
#include "engine/recognition/rater.h"

namespace comot {

struct WindowRecord {
  int32_t configuration = -1;  // index into LabelledDataset::configurations, -1 when unknown
  int32_t start_tick = 0;
  uint8_t label = 0;           // 1 = structured
  SwarmMeasures measures;      // the rater's window means (zero for imported data)
};

struct LabelledDataset {
  int agents = 0;
  int ticks_per_window = 0;
  std::vector<SwarmParams> configurations;
  std::vector<WindowRecord> windows;
  std::vector<float> features;  // windows × ticks × agents × kRawFeatureCount, row-major
  // The rater's verdict on each agent-row (see Rater); empty when unknown, as for imported data.
  std::vector<uint8_t> agent_labels;

  int64_t rows_per_window() const { return static_cast<int64_t>(agents) * ticks_per_window; }
  int64_t rows() const { return static_cast<int64_t>(windows.size()) * rows_per_window(); }
  const float* row(int64_t r) const { return features.data() + r * kRawFeatureCount; }
  const float* window_rows(size_t w) const { return row(static_cast<int64_t>(w) * rows_per_window()); }
  int64_t CountLabel(uint8_t label) const;

  // Appends the windows of `other` (same shape), renumbering its configurations.
  void Append(const LabelledDataset& other);
  // Keeps only the listed windows, in the given order.
  LabelledDataset Select(const std::vector<size_t>& window_indices) const;
};

}  // namespace comot
