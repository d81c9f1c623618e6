#include <gtest/gtest.h>

#include "engine/boids/boid_swarm_platform.h"
#include "engine/coverage/coverage.h"

namespace comot {
namespace {

TrajectoryFrame At(double seconds, std::vector<std::pair<double, double>> points) {
  TrajectoryFrame f;
  f.seconds = seconds;
  for (auto [x, y] : points) {
    f.swarm.x.push_back(x);
    f.swarm.y.push_back(y);
    f.swarm.vx.push_back(0);
    f.swarm.vy.push_back(0);
  }
  return f;
}

TEST(Coverage, CountsEachCellOnceOnAHandMadeTrajectory) {
  PlatformDescription arena;
  arena.arena_width = 20;
  arena.arena_height = 20;
  Trajectory t;
  t.frames.push_back(At(0.0, {{1, 1}, {1.5, 1.5}}));         // both in cell (0, 0)
  t.frames.push_back(At(0.5, {{3, 1}, {19.9, 19.9}}));       // (1, 0) and (9, 9)
  t.frames.push_back(At(1.0, {{3.5, 1.2}, {25, 5}}));        // revisit; one outside the arena
  t.frames.push_back(At(1.5, {{20, 20}, {0, 0}}));           // the far corner belongs to (9, 9)
  const CoverageCurve c = MeasureCoverage(t, arena);
  EXPECT_EQ(c.percent, (std::vector<double>{1, 3, 3, 3}));
  EXPECT_DOUBLE_EQ(c.max_percent, 3.0);
  EXPECT_DOUBLE_EQ(c.seconds_to_max, 0.5);
}

TEST(Coverage, SweepingEveryRowCoversEverything) {
  CoverageGrid grid(2.0, 2.0);
  for (double y = 0.1; y < 2.0; y += 0.2) {
    for (double x = 0.05; x < 2.0; x += 0.05) grid.Visit(x, y);
  }
  EXPECT_DOUBLE_EQ(grid.Percent(), 100.0);
  EXPECT_EQ(grid.covered_cells(), 100);
}

TEST(BoidSwarmPlatform, RunsBoidsBehindThePlatformInterface) {
  BoidSwarmPlatform boids;
  boids.Reset(4);
  SwarmParams p;
  p[Param::kVmax] = 3;
  p[Param::kVmin] = 1;
  p[Param::kRs] = p[Param::kRc] = p[Param::kRa] = 50;
  const Trajectory first = boids.Run(p, 5);
  const Trajectory second = boids.Run(p, 5);  // continues the same swarm
  ASSERT_EQ(first.frames.size(), 5u);
  EXPECT_DOUBLE_EQ(second.frames.front().seconds, 6.0);
  EXPECT_EQ(first.frames.back().swarm.size(), 200u);
  BoidSwarmPlatform again;
  again.Reset(4);
  EXPECT_EQ(again.Run(p, 5).frames.back().swarm.x, first.frames.back().swarm.x);
}

}  // namespace
}  // namespace comot
