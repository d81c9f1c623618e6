#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "data/bundled_data.h"
#include "engine/platform/presets.h"
#include "robot_gateways/sphero/sphero_swarm.h"

namespace comot {
namespace {

const std::vector<Preset>& Presets() {
  static const std::vector<Preset> presets = std::move(ParsePresets(embedded::PresetsJson())).value();
  return presets;
}

TEST(SpheroBoltModel, SpeedUnitsMapToTheTopSpeed) {
  for (int command : {255, 128, 80}) {
    SpheroBoltModel bolt(0, 0, 0, {}, 1);
    bolt.DriveWithHeading(command, 0);
    for (int i = 0; i < 100; ++i) bolt.Advance(0.05);  // 5 s: many time constants
    EXPECT_NEAR(bolt.speed(), 2.25 * command / 255.0, 1e-6) << command;
    EXPECT_NEAR(bolt.Report().vy, bolt.speed(), 1e-9);  // heading 0 is +y
  }
}

TEST(SpheroBoltModel, SpeedAndHeadingFollowFirstOrderResponses) {
  SpheroBoltParameters p;
  SpheroBoltModel bolt(0, 0, 0, p, 1);
  bolt.DriveWithHeading(255, 90);
  double t = 0;
  while (t < p.heading_time_constant - 1e-9) {
    bolt.Advance(0.001);
    t += 0.001;
  }
  // After one time constant a first-order system has covered 1 − 1/e of the step.
  EXPECT_NEAR(bolt.heading_degrees(), 90.0 * (1 - std::exp(-1.0)), 0.5);
  while (t < p.speed_time_constant - 1e-9) {
    bolt.Advance(0.001);
    t += 0.001;
  }
  EXPECT_NEAR(bolt.speed(), 2.25 * (1 - std::exp(-1.0)), 0.01);
  // Turns take the short way round: from 90° to 350° is −100°, not +260°.
  bolt.DriveWithHeading(255, 350);
  bolt.Advance(0.01);
  EXPECT_LT(bolt.heading_degrees(), 90.0);
}

TEST(SpheroBoltModel, LocatorResetsAndDriftMatchesTheConfiguredRandomWalk) {
  // Each robot drives 16 m straight; the locator error per axis must have sd 0.02 · sqrt(16) = 0.08 m.
  constexpr int kRobots = 400;
  double sum_x = 0, sum_xx = 0;
  for (int seed = 0; seed < kRobots; ++seed) {
    SpheroBoltModel bolt(1.0, 1.0, 90, {}, static_cast<uint64_t>(seed));
    bolt.ResetLocator();
    EXPECT_DOUBLE_EQ(bolt.Report().x, 0.0);
    bolt.DriveWithHeading(255, 90);
    double distance = 0, last_x = bolt.true_x();
    while (distance < 16.0) {
      bolt.Advance(0.01);
      distance += std::fabs(bolt.true_x() - last_x);
      last_x = bolt.true_x();
    }
    const double error_y = bolt.Report().y - (bolt.true_y() - 1.0);
    sum_x += error_y;
    sum_xx += error_y * error_y;
  }
  const double mean = sum_x / kRobots;
  const double sd = std::sqrt(sum_xx / kRobots - mean * mean);
  EXPECT_NEAR(sd, 0.08, 0.08 * 0.12);
  EXPECT_NEAR(mean, 0.0, 3 * 0.08 / std::sqrt(kRobots));
}

TEST(SpheroSwarm, VirtualWallsHoldForEveryPaperPreset) {
  for (const Preset& preset : PresetsOf(Presets(), "spherobolt")) {
    SpheroSwarm swarm;
    swarm.Reset(3);
    const Trajectory run = swarm.Run(preset.params, 4 * 300);  // five minutes
    double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
    for (const TrajectoryFrame& f : run.frames) {
      for (size_t i = 0; i < f.swarm.size(); ++i) {
        min_x = std::min(min_x, f.swarm.x[i]);
        max_x = std::max(max_x, f.swarm.x[i]);
        min_y = std::min(min_y, f.swarm.y[i]);
        max_y = std::max(max_y, f.swarm.y[i]);
      }
    }
    // The controller turns when the point 50 cm ahead leaves the area; lags let a robot overshoot a
    // little, never far.
    EXPECT_GE(min_x, -15.0) << preset.name;
    EXPECT_LE(max_x, 215.0) << preset.name;
    EXPECT_GE(min_y, -15.0) << preset.name;
    EXPECT_LE(max_y, 215.0) << preset.name;
    // And the robots do go places: at 70–80 speed units they cross most of the area.
    EXPECT_GT(max_x - min_x, 100.0) << preset.name;
  }
}

TEST(SpheroSwarm, ReportsPlatformUnitsAndIsDeterministic) {
  const Preset* sc1 = FindPreset(Presets(), "spherobolt", "SC1");
  ASSERT_NE(sc1, nullptr);
  SpheroSwarm a, b, c;
  a.Reset(11);
  b.Reset(11);
  c.Reset(12);
  const Trajectory ta = a.Run(sc1->params, 40), tb = b.Run(sc1->params, 40), tc = c.Run(sc1->params, 40);
  ASSERT_EQ(ta.frames.size(), 40u);
  EXPECT_DOUBLE_EQ(ta.frames.back().seconds, 10.0);
  EXPECT_EQ(ta.frames.back().swarm.x, tb.frames.back().swarm.x);
  EXPECT_NE(ta.frames.back().swarm.x, tc.frames.back().swarm.x);
  // Speeds stay where the controller clamps them: [Vmin, Vmax] = [70, 80] speed units, once up to speed.
  for (size_t i = 0; i < 3; ++i) {
    const double speed = std::hypot(ta.frames.back().swarm.vx[i], ta.frames.back().swarm.vy[i]);
    EXPECT_GT(speed, 60.0);
    EXPECT_LT(speed, 82.0);
  }
}

TEST(Presets, PresetsOfKeepsOnePlatformInOrderAndOptionallyOneIntent) {
  const std::vector<Preset> presets = {{"spherobolt", "SR1", "", "random", {}},
                                       {"pioneer3dx", "PC1", "", "collective", {}},
                                       {"spherobolt", "SC1", "", "collective", {}},
                                       {"spherobolt", "SR2", "", "random", {}}};
  const auto names = [](const std::vector<Preset>& of) {
    std::vector<std::string> out;
    for (const Preset& p : of) out.push_back(p.name);
    return out;
  };
  EXPECT_EQ(names(PresetsOf(presets, "spherobolt")), (std::vector<std::string>{"SR1", "SC1", "SR2"}));
  EXPECT_EQ(names(PresetsOf(presets, "spherobolt", "random")), (std::vector<std::string>{"SR1", "SR2"}));
  EXPECT_TRUE(PresetsOf(presets, "pioneer3dx", "random").empty());
  EXPECT_TRUE(PresetsOf(presets, "boids").empty());
  // The paper's Table 1 and 2: six random and six collective Sphero configurations.
  EXPECT_EQ(PresetsOf(Presets(), "spherobolt", "random").size(), 6u);
  EXPECT_EQ(PresetsOf(Presets(), "spherobolt", "collective").size(), 6u);
}

}  // namespace
}  // namespace comot
