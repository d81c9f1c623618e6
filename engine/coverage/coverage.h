// Area coverage, the paper's task metric (§4.5, Table 4, Fig. 12): the arena is cut into a 10 × 10
// grid; a cell is covered once any robot has been in it. Reported as the covered percentage over time
// and the time at which the final maximum was first reached.
#pragma once

#include <algorithm>
#include <vector>

#include "engine/platform/platform_description.h"
#include "engine/platform/swarm_platform.h"

namespace comot {

class CoverageGrid {
 public:
  CoverageGrid(double width, double height, int columns = 10, int rows = 10);

  // Marks the cell holding (x, y); points outside the arena count for nothing.
  void Visit(double x, double y);
  double Percent() const;
  int covered_cells() const { return covered_; }

 private:
  double width_, height_;
  int columns_, rows_;
  std::vector<bool> visited_;
  int covered_ = 0;
};

struct CoverageCurve {
  std::vector<double> seconds;  // one entry per trajectory frame
  std::vector<double> percent;
  double max_percent = 0.0;
  double seconds_to_max = 0.0;  // first time the maximum was reached
};

CoverageCurve MeasureCoverage(const Trajectory& trajectory, const PlatformDescription& platform,
                              int cells_per_side = 10);

}  // namespace comot
