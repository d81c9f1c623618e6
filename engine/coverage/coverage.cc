#include "engine/coverage/coverage.h"

namespace comot {

CoverageGrid::CoverageGrid(double width, double height, int columns, int rows)
    : width_(width), height_(height), columns_(columns), rows_(rows),
      visited_(static_cast<size_t>(columns) * static_cast<size_t>(rows), false) {}

void CoverageGrid::Visit(double x, double y) {
  if (!(x >= 0.0 && x <= width_ && y >= 0.0 && y <= height_)) return;
  const int cx = std::min(columns_ - 1, static_cast<int>(x / width_ * columns_));
  const int cy = std::min(rows_ - 1, static_cast<int>(y / height_ * rows_));
  const size_t cell = static_cast<size_t>(cy) * static_cast<size_t>(columns_) + static_cast<size_t>(cx);
  if (!visited_[cell]) {
    visited_[cell] = true;
    ++covered_;
  }
}

double CoverageGrid::Percent() const {
  return 100.0 * covered_ / static_cast<double>(visited_.size());
}

CoverageCurve MeasureCoverage(const Trajectory& trajectory, const PlatformDescription& platform,
                              int cells_per_side) {
  CoverageGrid grid(platform.arena_width, platform.arena_height, cells_per_side, cells_per_side);
  CoverageCurve curve;
  for (const TrajectoryFrame& frame : trajectory.frames) {
    for (size_t i = 0; i < frame.swarm.size(); ++i) grid.Visit(frame.swarm.x[i], frame.swarm.y[i]);
    curve.seconds.push_back(frame.seconds);
    curve.percent.push_back(grid.Percent());
    if (grid.Percent() > curve.max_percent) {
      curve.max_percent = grid.Percent();
      curve.seconds_to_max = frame.seconds;
    }
  }
  return curve;
}

}  // namespace comot
