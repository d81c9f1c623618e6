// The robot data a transfer library is built from (Fig. 3–4): behaviours of one platform, each a
// configuration labelled random or collective with the temporal features of its run.
#pragma once

#include <string>
#include <vector>

#include "engine/features/feature_view.h"
#include "engine/platform/swarm_params.h"
#include "engine/transfer/feature_distribution.h"

namespace comot {

struct RobotBehaviour {
  std::string name;         // a preset ("SR1") or where a tuned behaviour came from ("tuned:SR1")
  bool collective = false;  // Table 2 / tuned by CoMoT (1) or Table 1 random (0)
  SwarmParams params;       // robot units
  std::vector<double> raw_rows;  // kRawFeatureCount features per robot per tick (TrajectoryFeatures)

  size_t rows() const;
};

struct RobotDataset {
  std::vector<RobotBehaviour> behaviours;

  int random_count() const;
  int collective_count() const;
};

// One row of the 11 parameters per behaviour, and its label.
FeatureTable ConfigurationTable(const RobotDataset& data, std::vector<uint8_t>* labels = nullptr);
// Every feature row of every behaviour on the view, and its behaviour's label.
FeatureTable FeatureRowTable(const RobotDataset& data, FeatureView view, std::vector<uint8_t>* labels = nullptr);

}  // namespace comot
