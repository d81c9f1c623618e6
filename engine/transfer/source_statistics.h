// SourceStatistics: the boid side of every transfer library, summarised once from the labelled boid
// data set (DESIGN §3.5) and shipped as data/source_statistics.json (`make source-statistics`).
//
// It keeps the two classes apart — configurations and feature rows of structured windows, and of
// unstructured ones, on shared ranges — because a library's Eq. 3 / robust mapping moves the robot
// data's centre onto the source's centre: statistics dominated by one class push every transferred
// robot row to that class. A library mixes the classes at the share it needs (0.5 = class-balanced,
// or the robot data's own collective share) and records which.
#pragma once

#include <map>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "engine/common/status.h"
#include "engine/features/feature_view.h"
#include "engine/recognition/labelled_dataset.h"
#include "engine/transfer/feature_distribution.h"

namespace comot {

struct SourceStatistics {
  // The 11 parameters of each window's configuration (one row per window, labelled by it).
  ClassDistributions configurations;
  // Agent-rows projected on each view, labelled by their window.
  std::map<FeatureView, ClassDistributions> features;
  int fine_bins = kDefaultFineBins;
  nlohmann::json provenance = nlohmann::json::object();  // how the data set was made

  // Content hash (FNV-1a 64, hex) of everything but the provenance.
  std::string Id() const;
  std::string ToJson() const;
  static Result<SourceStatistics> FromJson(std::string_view text);
};

// Summarises a generated data set (its windows must know their configurations) on every view.
Result<SourceStatistics> ComputeSourceStatistics(const LabelledDataset& data, int fine_bins = kDefaultFineBins,
                                                 nlohmann::json provenance = nlohmann::json::object());

}  // namespace comot
