#include "engine/transfer/grounded_configuration.h"

#include <algorithm>
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/common/rng.h"
#include "engine/platform/param_sampling.h"
#include "robot_gateways/sphero/sphero_swarm.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

SwarmParams Apply(const TransferMapping& m, const SwarmParams& p) {
  SwarmParams out;
  for (int k = 0; k < kParamCount; ++k) out.values[k] = m.Apply(k, p.values[k]);
  return out;
}

// 3 BOLTs in 2 × 2 m against 200 boids in 1000 × 1000: the same neighbours per radius at
// L = sqrt(ρ_sphero / ρ_boid) boid units per cm; a speed unit covers 225/255 cm/s × 0.25 s per tick.
TEST(GroundedConfiguration, ScalesFollowDensityTickAndSpeedUnit) {
  Result<SimilarityScales> s = ScalesBetween(SpheroPlatform(), BoidPlatform());
  ASSERT_TRUE(s.ok()) << s.status().message();
  const double length = std::sqrt((3.0 / 40000.0) / (200.0 / 1e6));
  EXPECT_NEAR(s->length, length, 1e-12);
  EXPECT_NEAR(s->weight, 225.0 / 255.0 * 0.25, 1e-12);
  EXPECT_NEAR(s->speed, length * 225.0 / 255.0 * 0.25, 1e-12);
  Result<SimilarityScales> back = ScalesBetween(BoidPlatform(), SpheroPlatform());
  ASSERT_TRUE(back.ok());
  EXPECT_NEAR(back->length * s->length, 1.0, 1e-12);
  EXPECT_NEAR(back->speed * s->speed, 1.0, 1e-12);
  EXPECT_NEAR(back->weight * s->weight, 1.0, 1e-12);
}

TEST(GroundedConfiguration, NeedsToKnowHowFarASpeedUnitGoes) {
  PlatformDescription bare = SpheroPlatform();
  bare.physics = {};
  Result<TransferMapping> m = GroundedMapping(bare, BoidPlatform());
  ASSERT_FALSE(m.ok());
  EXPECT_THAT(m.status().message(), HasSubstr("physics.speed_unit_per_second"));
  EXPECT_THAT(m.status().message(), HasSubstr("or choose configuration algorithm1"));
}

TEST(GroundedConfiguration, ProjectionMakesTheRobotsPhysicsHold) {
  const PlatformDescription robot = SpheroPlatform();
  Rng rng(3);
  for (int i = 0; i < 500; ++i) {
    const SwarmParams p = ProjectFeasible(robot, SampleUniform(robot, rng));
    const double vmax = p[Param::kVmax];
    EXPECT_TRUE(Validate(robot, p).ok());
    EXPECT_GE(p[Param::kVmin], 0.5 * vmax - 1e-9);
    EXPECT_GE(p[Param::kVmin], 1.2 * robot.collective.min_speed - 1e-9);
    const double stopping = vmax * vmax / (2 * robot.physics.max_deceleration) * robot.physics.speed_unit_per_second;
    EXPECT_GE(p[Param::kRs], stopping + robot.physics.body_length - 1e-9);
    EXPECT_EQ(p[Param::kPs], 1.0);
    EXPECT_EQ(p[Param::kPc], 1.0);
    const double inner_half = 0.5 * std::min(p[Param::kRa], p[Param::kRc]);
    const bool strongest_separation = p[Param::kWs] == robot.bound(Param::kWs).max;
    if (!strongest_separation) {
      EXPECT_LE(p[Param::kRs], std::max(stopping + robot.physics.body_length, inner_half) + 1e-9);
    }
    EXPECT_NEAR(p[Param::kWs] * p[Param::kRs], vmax, 1e-9);
    const double two_neighbours = std::sqrt(2.0 / (std::acos(-1.0) * 3.0 / 40000.0));
    EXPECT_GE(p[Param::kRa], two_neighbours - 1e-9);
    EXPECT_GE(p[Param::kRc], two_neighbours - 1e-9);
    EXPECT_LE(p[Param::kWc], 2.0 * vmax / p[Param::kRc] + 1e-9);
    // Feasible stays feasible: the projection is idempotent.
    const SwarmParams again = ProjectFeasible(robot, p);
    for (int k = 0; k < kParamCount; ++k) EXPECT_NEAR(again.values[k], p.values[k], 1e-9) << kParamNames[k];
  }
}

// Inside the feasible set, and where neither side's bounds clamp, B2R ∘ R2B is the identity.
TEST(GroundedConfiguration, DirectionsAreExactInversesInsideTheFeasibleSet) {
  const PlatformDescription robot = SpheroPlatform(), boids = BoidPlatform();
  const TransferMapping r2b = *GroundedMapping(robot, boids);
  const TransferMapping b2r = *GroundedMapping(boids, robot);
  Rng rng(5);
  int checked = 0;
  for (int i = 0; i < 2000; ++i) {
    const SwarmParams r = ProjectFeasible(robot, SampleUniform(robot, rng));
    const SwarmParams b = Apply(r2b, r);
    // Where R2B clamped to the boid bounds it cannot be inverted: the scaled value left them.
    bool clamped = false;
    for (int k = 0; k < kParamCount; ++k) {
      const double scaled = r.values[k] * r2b.features[k].source_stats.sd;
      clamped = clamped || scaled < boids.bounds[k].min || scaled > boids.bounds[k].max;
    }
    if (clamped) continue;
    const SwarmParams back = ProjectFeasible(robot, Apply(b2r, b));
    for (int k = 0; k < kParamCount; ++k) {
      EXPECT_NEAR(back.values[k], r.values[k], 1e-9 * std::max(1.0, std::fabs(r.values[k]))) << kParamNames[k];
    }
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

}  // namespace
}  // namespace comot
