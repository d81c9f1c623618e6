#include "engine/platform/trajectory_features.h"

namespace comot {

std::vector<double> TrajectoryFeatures(const Trajectory& trajectory, const SwarmParams& params) {
  FeatureExtractor extractor;
  const NeighbourRadii radii = RadiiOf(params);
  std::vector<double> rows, frame_rows;
  for (const TrajectoryFrame& frame : trajectory.frames) {
    extractor.Compute(frame.swarm, radii, &frame_rows);
    rows.insert(rows.end(), frame_rows.begin(), frame_rows.end());
  }
  return rows;
}

}  // namespace comot
