#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "engine/platform/platform_description.h"
#include "engine/platform/param_sampling.h"

namespace comot {
namespace {

TEST(SwarmParams, NamesLookUpCaseInsensitively) {
  EXPECT_EQ(ParamFromName("vmax"), Param::kVmax);
  EXPECT_EQ(ParamFromName("Pa"), Param::kPa);
  EXPECT_EQ(ParamFromName("Wx"), std::nullopt);
}

TEST(SwarmParams, ClampKeepsBoundsAndVminBelowVmax) {
  const PlatformDescription boids = BoidPlatform();
  SwarmParams p;
  p.values.fill(1e9);
  p[Param::kVmax] = 2.0;
  p[Param::kVmin] = 5.0;
  p[Param::kWs] = -3.0;
  const SwarmParams c = Clamp(boids, p);
  EXPECT_DOUBLE_EQ(c[Param::kWs], 0.0);
  EXPECT_DOUBLE_EQ(c[Param::kRc], 500.0);
  EXPECT_DOUBLE_EQ(c[Param::kVmax], 2.0);
  EXPECT_DOUBLE_EQ(c[Param::kVmin], 2.0);
  EXPECT_TRUE(Validate(boids, c).ok());
}

TEST(SwarmParams, ValidateNamesTheBadParameter) {
  const PlatformDescription boids = BoidPlatform();
  Rng rng(3);
  SwarmParams p = SampleUniform(boids, rng);
  ASSERT_TRUE(Validate(boids, p).ok());
  p[Param::kRa] = 900.0;
  Status s = Validate(boids, p);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("Ra"), std::string::npos) << s.message();
  p[Param::kRa] = std::numeric_limits<double>::quiet_NaN();
  s = Validate(boids, p);
  EXPECT_NE(s.message().find("Ra is not a finite number"), std::string::npos) << s.message();
}

TEST(SwarmParams, ActionScaleIsTenPercentOfEachRange) {
  // On the paper's implied ranges ω is exactly the paper's vector.
  PlatformDescription paper = BoidPlatform();
  const double ranges[kParamCount][2] = {{0, 5}, {0, 5}, {0, 5}, {0, 1}, {0, 1}, {0, 100},
                                         {0, 500}, {0, 500}, {0, 1}, {0, 1}, {0, 1}};
  for (int i = 0; i < kParamCount; ++i) paper.bounds[i] = {ranges[i][0], ranges[i][1]};
  const SwarmParams omega = ActionScale(paper);
  const double expected[kParamCount] = {0.5, 0.5, 0.5, 0.1, 0.1, 10, 50, 50, 0.1, 0.1, 0.1};
  for (int i = 0; i < kParamCount; ++i) EXPECT_NEAR(omega.values[i], expected[i], 1e-12) << i;
}

TEST(SwarmParams, NormaliseRoundTrips) {
  const PlatformDescription boids = BoidPlatform();
  Rng rng(5);
  const SwarmParams p = SampleStructuredBiased(boids, rng);
  const SwarmParams unit = Normalise(boids, p);
  for (double v : unit.values) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
  const SwarmParams back = Denormalise(boids, unit);
  for (int i = 0; i < kParamCount; ++i) EXPECT_NEAR(back.values[i], p.values[i], 1e-9);
}

TEST(SwarmParams, SamplersStayInBoundsWithVminBelowVmax) {
  const PlatformDescription boids = BoidPlatform();
  Rng rng(11);
  for (int i = 0; i < 1000; ++i) {
    const SwarmParams u = SampleUniform(boids, rng);
    const SwarmParams b = SampleStructuredBiased(boids, rng);
    ASSERT_TRUE(Validate(boids, u).ok()) << Validate(boids, u).message();
    ASSERT_TRUE(Validate(boids, b).ok()) << Validate(boids, b).message();
    EXPECT_GE(b[Param::kWa], 0.3 - 1e-12);
    EXPECT_LE(b[Param::kWs], 0.3 + 1e-12);
    EXPECT_GE(b[Param::kRc], 149.6 - 1e-9);
  }
}

}  // namespace
}  // namespace comot
