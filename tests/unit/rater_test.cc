#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "engine/common/rng.h"
#include "engine/recognition/rater.h"

namespace comot {
namespace {

// A block of agents 10 units apart starting at (x0, y0), heading `heading` (radians) ± noise.
void AddBlock(SwarmFrame& f, int count, double x0, double y0, double heading, double noise, Rng& rng) {
  for (int i = 0; i < count; ++i) {
    const double h = heading + rng.Uniform(-noise, noise);
    f.x.push_back(x0 + 10.0 * (i % 10));
    f.y.push_back(y0 + 10.0 * (i / 10));
    f.vx.push_back(3.0 * std::cos(h));
    f.vy.push_back(3.0 * std::sin(h));
  }
}

RaterConfig Global() {
  RaterConfig c;
  c.kind = RaterKind::kGlobal;
  return c;
}

TEST(Rater, AlignedGroupedSwarmIsStructuredByBothDefinitions) {
  Rng rng(1);
  SwarmFrame f;
  AddBlock(f, 200, 100, 100, 0.3, 0.2, rng);
  Rater local{RaterConfig{}}, global{Global()};
  const SwarmMeasures m = local.Measure(f);
  EXPECT_GT(m.flocking_share, 0.95);
  EXPECT_GT(m.polarisation, 0.95);
  EXPECT_DOUBLE_EQ(m.largest_group, 1.0);
  EXPECT_TRUE(local.Structured(m));
  EXPECT_TRUE(global.Structured(global.Measure(f)));
}

TEST(Rater, RandomHeadingsAreNotStructured) {
  Rng rng(2);
  SwarmFrame f;
  AddBlock(f, 200, 100, 100, 0.0, std::numbers::pi, rng);
  Rater local{RaterConfig{}}, global{Global()};
  const SwarmMeasures m = local.Measure(f);
  EXPECT_LT(m.flocking_share, 0.2);
  EXPECT_LT(m.polarisation, 0.3);
  EXPECT_FALSE(local.Structured(m));
  EXPECT_FALSE(global.Structured(global.Measure(f)));
}

TEST(Rater, ScatteredAlignedAgentsAreNotStructured) {
  Rng rng(3);
  SwarmFrame f;
  for (int i = 0; i < 200; ++i) {  // 200 agents 70 units apart: nobody within the 50-unit link
    f.x.push_back(70.0 * (i % 14));
    f.y.push_back(70.0 * (i / 14));
    f.vx.push_back(1.0);
    f.vy.push_back(0.0);
  }
  Rater local{RaterConfig{}}, global{Global()};
  const SwarmMeasures m = local.Measure(f);
  EXPECT_DOUBLE_EQ(m.flocking_share, 0.0);
  EXPECT_DOUBLE_EQ(m.polarisation, 1.0);
  EXPECT_DOUBLE_EQ(m.largest_group, 1.0 / 200.0);
  EXPECT_FALSE(local.Structured(m));
  EXPECT_FALSE(global.Structured(global.Measure(f)));
}

TEST(Rater, SeparateCoherentFlocksAreLocallyButNotGloballyStructured) {
  Rng rng(4);
  SwarmFrame f;
  AddBlock(f, 100, 100, 100, 0.0, 0.1, rng);
  AddBlock(f, 100, 700, 700, std::numbers::pi, 0.1, rng);
  Rater local{RaterConfig{}}, global{Global()};
  const SwarmMeasures m = local.Measure(f);
  EXPECT_GT(m.flocking_share, 0.95);
  EXPECT_LT(m.polarisation, 0.2);
  EXPECT_DOUBLE_EQ(m.largest_group, 0.5);
  EXPECT_TRUE(local.Structured(m));
  EXPECT_FALSE(global.Structured(global.Measure(f)));
}

TEST(Rater, WindowVerdictUsesTheMeanOfItsFrames) {
  WindowMeasures window;
  window.Add({0.9, 0.0, 0.0});
  window.Add({0.2, 0.0, 0.0});
  EXPECT_EQ(window.frames(), 2);
  EXPECT_DOUBLE_EQ(window.Mean().flocking_share, 0.55);
  Rater local{RaterConfig{}};
  EXPECT_TRUE(local.Structured(window.Mean()));
  EXPECT_EQ(RaterFromName("global"), RaterKind::kGlobal);
  EXPECT_EQ(RaterFromName("human"), std::nullopt);
}

}  // namespace
}  // namespace comot
