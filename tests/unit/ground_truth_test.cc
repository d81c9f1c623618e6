#include "engine/recognition/ground_truth.h"

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "data/bundled_data.h"
#include "engine/platform/presets.h"
#include "robot_gateways/sphero/sphero_swarm.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

// Robots at (x, y) all moving with (vx, vy), in platform units.
TrajectoryFrame FrameOf(const std::vector<std::pair<double, double>>& positions, double vx, double vy,
                        double seconds = 0.0) {
  TrajectoryFrame f;
  f.seconds = seconds;
  f.swarm.Resize(positions.size());
  for (size_t i = 0; i < positions.size(); ++i) {
    f.swarm.x[i] = positions[i].first;
    f.swarm.y[i] = positions[i].second;
    f.swarm.vx[i] = vx;
    f.swarm.vy[i] = vy;
  }
  f.heading.assign(positions.size(), std::atan2(vy, vx));
  return f;
}

GroundTruth Sphero() { return std::move(GroundTruth::For(SpheroPlatform())).value(); }

TEST(GroundTruth, NeedsThePlatformsCriteria) {
  PlatformDescription bare = SpheroPlatform();
  bare.collective = {};
  Result<GroundTruth> judge = GroundTruth::For(bare);
  ASSERT_FALSE(judge.ok());
  EXPECT_EQ(judge.status().code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(judge.status().message(), HasSubstr("spherobolt describes no collective criteria"));
}

TEST(GroundTruth, AnAlignedSpacedMovingSwarmIsCollective) {
  GroundTruth judge = Sphero();
  const TrajectoryFrame f = FrameOf({{50, 50}, {70, 50}, {60, 65}}, 40, 30);  // 20 cm apart, 50 units
  const SwarmOrder order = judge.Measure(f.swarm);
  EXPECT_NEAR(order.polarisation, 1.0, 1e-12);
  EXPECT_NEAR(order.largest_group, 1.0, 1e-12);
  EXPECT_NEAR(order.speed, 50.0, 1e-12);
  EXPECT_NEAR(order.spacing_bodies, std::hypot(10.0, 15.0) / 7.3, 1e-9);  // every nearest pair: (±10, 15)
  EXPECT_EQ(order.contact_share, 0.0);
  EXPECT_TRUE(judge.JudgeWindow(std::vector{f, f}).collective);
}

TEST(GroundTruth, EachThresholdAloneRejects) {
  GroundTruth judge = Sphero();
  // Headings apart: polarisation |(1,0) + (0,1) + (-1,0)| / 3 = 1/3.
  TrajectoryFrame apart = FrameOf({{50, 50}, {70, 50}, {60, 65}}, 50, 0);
  apart.swarm.vx[1] = 0, apart.swarm.vy[1] = 50;
  apart.swarm.vx[2] = -50;
  EXPECT_FALSE(judge.JudgeWindow(std::vector{apart}).collective);
  EXPECT_NEAR(judge.Measure(apart.swarm).polarisation, 1.0 / 3.0, 1e-12);
  // One robot a metre away from the other two: not all three are linked at 60 cm.
  const TrajectoryFrame split = FrameOf({{50, 50}, {70, 50}, {170, 150}}, 50, 0);
  EXPECT_NEAR(judge.Measure(split.swarm).largest_group, 2.0 / 3.0, 1e-12);
  EXPECT_FALSE(judge.JudgeWindow(std::vector{split}).collective);
  // Piled up: 5 cm between centres is under 1.5 bodies and in contact.
  const TrajectoryFrame pile = FrameOf({{50, 50}, {55, 50}, {52, 54}}, 50, 0);
  EXPECT_EQ(judge.Measure(pile.swarm).contact_share, 1.0);
  EXPECT_FALSE(judge.JudgeWindow(std::vector{pile}).collective);
  // Parked, or crawling below 35 units.
  EXPECT_FALSE(judge.JudgeWindow(std::vector{FrameOf({{50, 50}, {70, 50}, {60, 65}}, 30, 0)}).collective);
}

TEST(GroundTruth, ABehaviourIsJudgedOnItsWindowsAfterTheTransient) {
  GroundTruth judge = Sphero();  // 0.25 s ticks, transient 10 s = 40 ticks
  Trajectory run;
  for (int t = 1; t <= 120; ++t) {
    // Disordered for the first 10 s, then a flock; times as a run reports them (after each tick).
    const double s = 0.25 * t;
    run.frames.push_back(s <= 10.0 ? FrameOf({{50, 50}, {170, 50}, {60, 165}}, 50, 0, s)
                                   : FrameOf({{50, 50}, {70, 50}, {60, 65}}, 50, 0, s));
  }
  const BehaviourVerdict verdict = judge.JudgeBehaviour(run);
  ASSERT_EQ(verdict.windows.size(), 8u);  // windows 5..12 of 12 start at or after 10 s
  EXPECT_EQ(verdict.first_window, 4u);    // windows[0] is the trajectory's fifth window
  EXPECT_EQ(verdict.collective_windows, 8);
  EXPECT_TRUE(verdict.collective);
  // Judged as if it were a stored replay starting at another clock.
  for (TrajectoryFrame& f : run.frames) f.seconds += 1000.0;
  EXPECT_EQ(judge.JudgeBehaviour(run).windows.size(), 8u);
  // Too short to be judged: not collective.
  run.frames.resize(40);
  EXPECT_TRUE(judge.JudgeBehaviour(run).windows.empty());
  EXPECT_FALSE(judge.JudgeBehaviour(run).collective);
}

// Calibration on the Sphero simulation, 100-window episodes over five seeds: the paper's strongly
// aligned hand-crafted presets (Table 2: SC1–3 and SC6, Wa ≥ 0.8) swarm on every seed, its random ones
// (Table 1) at most once in 30 runs. SC4 and SC5 (Wa = Wc = 0.5) are ambiguous here — polarisation
// 0.77–0.82 and two of three robots linked in a tenth of the time — and are not asserted either way.
TEST(GroundTruth, SpheroPresetsAreJudgedAsThePaperLabelsThemWhereTheyAreClear) {
  const std::vector<Preset> presets = std::move(ParsePresets(embedded::PresetsJson())).value();
  GroundTruth judge = Sphero();
  int random_judged_collective = 0;
  for (const Preset& preset : PresetsOf(presets, "spherobolt")) {
    int collective = 0;
    std::string measured;
    for (uint64_t seed = 1; seed <= 5; ++seed) {
      SpheroSwarm swarm;
      swarm.Reset(seed);
      const BehaviourVerdict verdict = judge.JudgeBehaviour(swarm.Run(preset.params, 1000));
      collective += verdict.collective ? 1 : 0;
      const SwarmOrder& m = verdict.mean;
      measured += " seed " + std::to_string(seed) + ": windows " + std::to_string(verdict.collective_share()) +
                  " pol " + std::to_string(m.polarisation) + " group " + std::to_string(m.largest_group) +
                  " spacing " + std::to_string(m.spacing_bodies) + " speed " + std::to_string(m.speed) + ";";
    }
    if (preset.intent == "random") random_judged_collective += collective;
    if (preset.intent == "collective" && preset.name != "SC4" && preset.name != "SC5") {
      EXPECT_EQ(collective, 5) << preset.name << measured;
    }
  }
  EXPECT_LE(random_judged_collective, 1);
}

}  // namespace
}  // namespace comot
