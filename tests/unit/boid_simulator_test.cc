#include <cmath>

#include <gtest/gtest.h>

#include "engine/boids/boid_simulator.h"
#include "engine/platform/param_sampling.h"
#include "engine/platform/platform_description.h"
#include "tests/unit/feature_reference.h"
#include "tests/unit/test_params.h"

namespace comot {
namespace {

SwarmParams Flocking() {
  return testing::Params("Ws=0.2,Wa=0.6,Wc=0.05,Vmax=4,Vmin=1,Rs=25,Rc=100,Ra=100,Ps=1,Pc=1,Pa=1");
}

double Speed(const SwarmFrame& f, size_t i) { return std::hypot(f.vx[i], f.vy[i]); }

TEST(BoidSimulator, SpeedsStayWithinVminVmaxAndAgentsInsideTheArena) {
  const PlatformDescription boids = BoidPlatform();
  Rng rng(1);
  for (int trial = 0; trial < 20; ++trial) {
    const SwarmParams p = SampleUniform(boids, rng);
    BoidSimulator sim({}, p, 100 + trial);
    for (int t = 0; t < 150; ++t) sim.Step();
    const SwarmFrame& f = sim.frame();
    for (size_t i = 0; i < f.size(); ++i) {
      ASSERT_LE(Speed(f, i), p[Param::kVmax] + 1e-9);
      ASSERT_GE(Speed(f, i), p[Param::kVmin] - 1e-9);
      ASSERT_GE(f.x[i], 0.0);
      ASSERT_LE(f.x[i], 1000.0);
      ASSERT_GE(f.y[i], 0.0);
      ASSERT_LE(f.y[i], 1000.0);
    }
  }
}

TEST(BoidSimulator, WallsReflectPositionAndVelocity) {
  SwarmParams p;  // all rules off: straight lines
  p[Param::kVmax] = 5.0;
  p[Param::kRs] = p[Param::kRc] = p[Param::kRa] = 10.0;
  BoidSimulator sim({1, 100.0, 100.0}, p, 3);
  // Run long enough that the agent must have met walls many times.
  const double vx0 = std::fabs(sim.frame().vx[0]);
  const double vy0 = std::fabs(sim.frame().vy[0]);
  for (int t = 0; t < 1000; ++t) {
    sim.Step();
    ASSERT_GE(sim.frame().x[0], 0.0);
    ASSERT_LE(sim.frame().x[0], 100.0);
    ASSERT_DOUBLE_EQ(std::fabs(sim.frame().vx[0]), vx0);
    ASSERT_DOUBLE_EQ(std::fabs(sim.frame().vy[0]), vy0);
  }
}

TEST(BoidSimulator, SameSeedSameSwarmOtherSeedOtherSwarm) {
  BoidSimulator a({}, Flocking(), 77), b({}, Flocking(), 77), c({}, Flocking(), 78);
  for (int t = 0; t < 300; ++t) {
    a.Step();
    b.Step();
    c.Step();
  }
  EXPECT_EQ(a.frame().x, b.frame().x);
  EXPECT_EQ(a.frame().vy, b.frame().vy);
  EXPECT_NE(a.frame().x, c.frame().x);
}

TEST(BoidSimulator, ProbabilityZeroTurnsEveryRuleOff) {
  SwarmParams p = Flocking();
  p[Param::kPs] = p[Param::kPc] = p[Param::kPa] = 0.0;
  BoidSimulator sim({}, p, 5);
  const SwarmFrame start = sim.frame();
  for (int t = 0; t < 50; ++t) sim.Step();
  for (size_t i = 0; i < start.size(); ++i) {
    // Only walls act: the velocity keeps its components up to sign.
    EXPECT_DOUBLE_EQ(std::fabs(sim.frame().vx[i]), std::fabs(start.vx[i]));
    EXPECT_DOUBLE_EQ(std::fabs(sim.frame().vy[i]), std::fabs(start.vy[i]));
  }
}

TEST(BoidSimulator, ProbabilityOneAppliesEquationOneToEveryAgent) {
  SwarmParams p = Flocking();
  BoidSimulator sim({}, p, 9);  // starts at flocking speeds
  p[Param::kVmax] = 1e6;        // then no clamp, so Eq. 1 can be checked exactly
  p[Param::kVmin] = 0.0;
  sim.SetParams(p);
  const SwarmFrame before = sim.frame();
  const std::vector<double> f = testing::ReferenceFeatures(before, RadiiOf(p));
  std::vector<double> reported;
  sim.Step(&reported);
  int checked = 0;
  for (size_t i = 0; i < before.size(); ++i) {
    const double* row = &f[i * kRawFeatureCount];
    const double vx = before.vx[i] + p[Param::kWs] * row[kSx] + p[Param::kWc] * row[kCx] +
                      p[Param::kWa] * row[kAx];
    const double vy = before.vy[i] + p[Param::kWs] * row[kSy] + p[Param::kWc] * row[kCy] +
                      p[Param::kWa] * row[kAy];
    const double x = before.x[i] + vx, y = before.y[i] + vy;
    if (x < 0 || x > 1000 || y < 0 || y > 1000) continue;  // reflected
    EXPECT_NEAR(sim.frame().vx[i], vx, 1e-9);
    EXPECT_NEAR(sim.frame().vy[i], vy, 1e-9);
    EXPECT_NEAR(sim.frame().x[i], x, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 150);
  // The features reported for the tick are those of the frame it started from.
  for (size_t k = 0; k < f.size(); ++k) ASSERT_NEAR(reported[k], f[k], 1e-9 * (1 + std::fabs(f[k])));
}

TEST(BoidSimulator, ProbabilityHalfAppliesARuleToAboutHalfTheAgents) {
  SwarmParams p = Flocking();
  p[Param::kWs] = p[Param::kWc] = 0.0;
  p[Param::kPa] = 0.5;
  p[Param::kVmax] = 1e6;
  p[Param::kVmin] = 0.0;
  p[Param::kRa] = 400;  // everybody has neighbours
  int changed = 0, total = 0;
  for (int seed = 0; seed < 20; ++seed) {
    BoidSimulator sim({}, Flocking(), seed);
    sim.SetParams(p);
    const SwarmFrame before = sim.frame();
    sim.Step();
    for (size_t i = 0; i < before.size(); ++i) {
      const bool reflected = std::signbit(before.vx[i]) != std::signbit(sim.frame().vx[i]);
      if (reflected) continue;
      changed += sim.frame().vx[i] != before.vx[i];
      ++total;
    }
  }
  EXPECT_NEAR(static_cast<double>(changed) / total, 0.5, 0.03);
}

TEST(BoidSimulator, ParameterChangesContinueTheRunningSwarm) {
  BoidSimulator sim({}, Flocking(), 21);
  for (int t = 0; t < 20; ++t) sim.Step();
  const SwarmFrame before = sim.frame();
  SwarmParams other = Flocking();
  other[Param::kWa] = 0.0;
  sim.SetParams(other);
  EXPECT_EQ(sim.frame().x, before.x);
  EXPECT_EQ(sim.tick(), 20);
  sim.Step();
  EXPECT_EQ(sim.params(), other);
  EXPECT_EQ(sim.tick(), 21);
}

}  // namespace
}  // namespace comot
