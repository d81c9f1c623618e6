#include "robot_gateways/sphero/bolt_fleet.h"

#include <algorithm>
#include <cmath>

namespace comot {

SimulatedBoltFleet::SimulatedBoltFleet(int robots, double arena_width_m, double arena_height_m,
                                       SpheroBoltParameters parameters, double substep_seconds)
    : count_(robots), width_(arena_width_m), height_(arena_height_m), parameters_(parameters),
      substep_seconds_(substep_seconds) {}

std::vector<BoltStart> SimulatedBoltFleet::Place(Rng& placement) {
  robots_.clear();
  std::vector<BoltStart> starts;
  while (static_cast<int>(robots_.size()) < count_) {
    const double x = placement.Uniform(0.3, width_ - 0.3), y = placement.Uniform(0.3, height_ - 0.3);
    bool clear = true;
    for (const BoltStart& other : starts) clear = clear && std::hypot(x - other.x, y - other.y) > 0.3;
    if (!clear) continue;
    robots_.emplace_back(x, y, placement.Uniform(0.0, 360.0), parameters_, placement.Next());
    robots_.back().ResetLocator();
    starts.push_back({x, y});
  }
  return starts;
}

std::vector<SpheroReport> SimulatedBoltFleet::Sense() {
  std::vector<SpheroReport> reports;
  reports.reserve(robots_.size());
  for (const SpheroBoltModel& robot : robots_) reports.push_back(robot.Report());
  return reports;
}

void SimulatedBoltFleet::Drive(size_t robot, int speed, int heading_degrees) {
  robots_.at(robot).DriveWithHeading(speed, heading_degrees);
}

void SimulatedBoltFleet::Advance(double seconds) {
  const int substeps = std::max(1, static_cast<int>(std::lround(seconds / substep_seconds_)));
  for (int s = 0; s < substeps; ++s) {
    for (SpheroBoltModel& robot : robots_) robot.Advance(seconds / substeps);
  }
}

}  // namespace comot
