#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "data/bundled_data.h"
#include "engine/platform/platform_json.h"
#include "engine/platform/presets.h"
#include "engine/recognition/ground_truth.h"
#include "robot_gateways/pioneer_sim/differential_drive.h"
#include "robot_gateways/pioneer_sim/pioneer_swarm.h"

namespace comot {
namespace {

using pioneer::DriveLimits;
using pioneer::UnicycleCommand;
using pioneer::WheelSpeeds;

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

const std::vector<Preset>& Presets() {
  static const std::vector<Preset> presets = std::move(ParsePresets(embedded::PresetsJson())).value();
  return presets;
}

// Parks every robot but the first along the bottom of the arena, out of the way of a test drive.
void ParkOthers(PioneerSwarm& swarm) {
  for (int i = 1; i < swarm.robot_count(); ++i) swarm.PlaceRobot(i, 2.0 + 2.0 * i, 1.5, kPi / 2);
}

// Heading of robot 0 over a trajectory, unwrapped so turn rates can be read off differences.
std::vector<double> UnwrappedHeadings(const Trajectory& t) {
  std::vector<double> out;
  for (const TrajectoryFrame& f : t.frames) {
    const double h = f.heading[0];
    out.push_back(out.empty() ? h : out.back() + pioneer::WrapAngle(h - out.back()));
  }
  return out;
}

// Mean speed of robot 0 along its path between frames `from` and `to`.
double PathSpeed(const Trajectory& t, size_t from, size_t to) {
  double length = 0.0;
  for (size_t k = from + 1; k <= to; ++k) {
    length += std::hypot(t.frames[k].swarm.x[0] - t.frames[k - 1].swarm.x[0],
                         t.frames[k].swarm.y[0] - t.frames[k - 1].swarm.y[0]);
  }
  return length / (t.frames[to].seconds - t.frames[from].seconds);
}

double Polarisation(const TrajectoryFrame& f) {
  double cx = 0.0, cy = 0.0;
  for (double h : f.heading) {
    cx += std::cos(h);
    cy += std::sin(h);
  }
  return std::hypot(cx, cy) / static_cast<double>(f.heading.size());
}

// ---------------------------------------------------------------- differential-drive math

TEST(DifferentialDrive, WheelConversionsAreExact) {
  const DriveLimits d;
  const WheelSpeeds straight = pioneer::ToWheels({0.5, 0.0}, d);
  EXPECT_DOUBLE_EQ(straight.left, 0.5 / 0.0975);
  EXPECT_DOUBLE_EQ(straight.right, 0.5 / 0.0975);
  const WheelSpeeds spin = pioneer::ToWheels({0.0, 1.0}, d);
  EXPECT_DOUBLE_EQ(spin.left, -0.16 / 0.0975);
  EXPECT_DOUBLE_EQ(spin.right, 0.16 / 0.0975);
  const WheelSpeeds arc = pioneer::ToWheels({0.4, -0.5}, d);
  EXPECT_DOUBLE_EQ(arc.left, (0.4 + 0.5 * 0.16) / 0.0975);
  EXPECT_DOUBLE_EQ(arc.right, (0.4 - 0.5 * 0.16) / 0.0975);
  const UnicycleCommand back = pioneer::FromWheels(arc, d);
  EXPECT_NEAR(back.v, 0.4, 1e-12);
  EXPECT_NEAR(back.omega, -0.5, 1e-12);
}

TEST(DifferentialDrive, SaturatedWheelsGiveUpSpeedBeforeTurning) {
  const DriveLimits d;
  // Turning takes 3 · 0.16 = 0.48 m/s of rim speed, leaving 1.5 − 0.48 for v.
  const UnicycleCommand c = pioneer::FromWheels(pioneer::ToWheels({1.5, 3.0}, d), d);
  EXPECT_NEAR(c.omega, 3.0, 1e-12);
  EXPECT_NEAR(c.v, 1.02, 1e-12);
  // Turning alone beyond the rim limit: ω itself is capped, v is 0.
  const UnicycleCommand spin = pioneer::FromWheels(pioneer::ToWheels({0.5, 20.0}, d), d);
  EXPECT_NEAR(spin.omega, 1.5 / 0.16, 1e-12);
  EXPECT_NEAR(spin.v, 0.0, 1e-12);
}

TEST(DifferentialDrive, TrackVelocityProjectsOnTheHeadingAndSteers) {
  const DriveLimits d;
  const UnicycleCommand ahead = pioneer::TrackVelocity(0.0, 0.8, kPi / 2, 1.0, d);
  EXPECT_DOUBLE_EQ(ahead.v, 0.8);
  EXPECT_NEAR(ahead.omega, 0.0, 1e-12);
  // Clamped to the speed limit, then to the robot's own maximum.
  EXPECT_DOUBLE_EQ(pioneer::TrackVelocity(2.0, 0.0, 0.0, 1.0, d).v, 1.0);
  EXPECT_DOUBLE_EQ(pioneer::TrackVelocity(2.0, 0.0, 0.0, 5.0, d).v, 1.2);
  // 60° to the left: half the speed, ω = gain · error.
  const UnicycleCommand left = pioneer::TrackVelocity(std::cos(60 * kDeg), std::sin(60 * kDeg), 0.0,
                                                      1.0, d);
  EXPECT_NEAR(left.v, 0.5, 1e-12);
  EXPECT_NEAR(left.omega, 3.0 * 60 * kDeg, 1e-12);
  // 120° to the right: turn in place at the rate the wheels can still stop from.
  const UnicycleCommand right =
      pioneer::TrackVelocity(std::cos(-120 * kDeg), std::sin(-120 * kDeg), 0.0, 1.0, d);
  EXPECT_DOUBLE_EQ(right.v, 0.0);
  EXPECT_NEAR(right.omega, -std::sqrt(2.0 * (2.0 / 0.32) * 120 * kDeg), 1e-12);
  // Behind across the ±π seam: capped at 300 °/s, either way round is fine.
  EXPECT_NEAR(std::fabs(pioneer::TrackVelocity(-1.0, 1e-9, 0.0, 1.0, d).omega), 300 * kDeg, 1e-9);
  EXPECT_DOUBLE_EQ(pioneer::TrackVelocity(0.0, 0.0, 1.0, 1.0, d).omega, 0.0);
}

TEST(DifferentialDrive, AccelerationLimitIsRespected) {
  const DriveLimits d;
  const double dt = 0.1;
  const double max_step = 1.0 * dt / 0.0975;  // 1 m/s² of rim speed, in rad/s per tick
  WheelSpeeds w;
  const WheelSpeeds target = pioneer::ToWheels({1.0, 2.0}, d);
  int ticks = 0;
  while ((w.left != target.left || w.right != target.right) && ticks < 100) {
    const WheelSpeeds next = pioneer::LimitAcceleration(w, target, dt, d);
    ASSERT_LE(std::fabs(next.left - w.left), max_step + 1e-12);
    ASSERT_LE(std::fabs(next.right - w.right), max_step + 1e-12);
    w = next;
    ++ticks;
  }
  // The faster wheel (1.32 m/s) needs ceil(13.2) ticks at 0.1 m/s per tick.
  EXPECT_EQ(ticks, 14);
  // Braking is limited too.
  const WheelSpeeds stop = pioneer::LimitAcceleration(w, {}, dt, d);
  EXPECT_NEAR(w.right - stop.right, max_step, 1e-12);
}

// ---------------------------------------------------------------- the platform

TEST(PioneerPlatform, DescribesEightRobotsInATwentyMetreArena) {
  const PlatformDescription p = PioneerPlatform();
  EXPECT_EQ(p.name, "pioneer3dx");
  EXPECT_EQ(p.agent_count, 8);
  EXPECT_EQ(p.arena_width, 20.0);
  EXPECT_EQ(p.arena_height, 20.0);
  EXPECT_EQ(p.tick_seconds, 0.1);
  EXPECT_EQ(p.UnitOf(Param::kRs), "m");
  EXPECT_EQ(p.UnitOf(Param::kVmax), "m/s");
  EXPECT_EQ(p.bound(Param::kVmax).max, 1.2);
  // Every paper preset lies inside the bounds.
  for (const Preset& preset : Presets()) {
    if (preset.platform == "pioneer3dx") {
      EXPECT_TRUE(Validate(p, preset.params).ok()) << preset.name;
    }
  }
}

TEST(PioneerPlatform, TheBundledDescriptionIsThisOne) {
  Result<std::vector<PlatformDescription>> bundled = ParsePlatforms(embedded::PlatformsJson());
  ASSERT_TRUE(bundled.ok()) << bundled.status().message();
  ASSERT_FALSE(bundled->empty());
  EXPECT_EQ(PlatformToJsonText(bundled->front()), PlatformToJsonText(PioneerPlatform()));
}

TEST(PioneerSwarm, ResetPlacesRobotsApartFromWallsAndEachOtherAtRest) {
  PioneerSwarm swarm(PioneerSwarmOptions::Spread());
  for (uint64_t seed = 0; seed < 20; ++seed) {
    swarm.Reset(seed);
    ASSERT_EQ(swarm.robot_count(), 8);
    EXPECT_EQ(swarm.seconds(), 0.0);
    for (int i = 0; i < 8; ++i) {
      const PioneerState s = swarm.robot(i).State();
      EXPECT_GE(s.x, 1.0);
      EXPECT_LE(s.x, 19.0);
      EXPECT_GE(s.y, 1.0);
      EXPECT_LE(s.y, 19.0);
      EXPECT_EQ(s.vx, 0.0);
      EXPECT_EQ(s.vy, 0.0);
      for (int j = 0; j < i; ++j) {
        const PioneerState o = swarm.robot(j).State();
        EXPECT_GE(std::hypot(s.x - o.x, s.y - o.y), 1.0 - 1e-6);
      }
    }
  }
}

// ---------------------------------------------------------------- drive accuracy

// Robot 0 driven open loop at (v, ω) for `ticks` ticks, and its motion as the physics' wheel speeds
// give it through the differential-drive equations, averaged from tick `steady` on.
struct Drive {
  Trajectory trajectory;
  UnicycleCommand from_wheels;
};

Drive DriveRobot0(PioneerSwarm& swarm, double v, double omega, int ticks, int steady) {
  Drive d;
  for (int k = 0; k < ticks; ++k) {
    d.trajectory.frames.push_back(swarm.DriveOpenLoop(0, v, omega, 1).frames[0]);
    if (k >= steady) {
      const UnicycleCommand w =
          pioneer::FromWheels(swarm.robot(0).MeasuredWheelSpeeds(), DriveLimits{});
      d.from_wheels.v += w.v / (ticks - steady);
      d.from_wheels.omega += w.omega / (ticks - steady);
    }
  }
  return d;
}

// Steady state: from 2 s on (the ramps to these speeds take at most 0.5 s) to the 10th second.
constexpr int kTicks = 100;
constexpr int kSteady = 20;

TEST(PioneerDrive, StraightLineSpeedIsReached) {
  PioneerSwarm swarm;
  ParkOthers(swarm);
  swarm.PlaceRobot(0, 3.0, 10.0, 0.0);
  const Drive d = DriveRobot0(swarm, 0.5, 0.0, kTicks, kSteady);
  const Trajectory& t = d.trajectory;
  const double speed = PathSpeed(t, kSteady, kTicks - 1);
  const double drift = t.frames.back().heading[0];
  std::printf("straight: commanded 0.5 m/s, measured %.4f m/s (%+.2f %%), from the wheels %.4f m/s; "
              "heading drift %.2f deg over %.1f m\n",
              speed, 100.0 * (speed / 0.5 - 1.0), d.from_wheels.v, drift / kDeg,
              t.frames.back().swarm.x[0] - 3.0);
  EXPECT_NEAR(speed, 0.5, 0.05 * 0.5);
  EXPECT_NEAR(d.from_wheels.v, speed, 0.05 * 0.5);
  EXPECT_NEAR(d.from_wheels.omega, 0.0, 0.02);
  // Open loop a real robot drifts too; this one keeps within a few degrees over 5 m.
  EXPECT_LT(std::fabs(drift), 3 * kDeg);
  EXPECT_GT(swarm.robot(0).Uprightness(), 0.99);
}

TEST(PioneerDrive, TurnInPlaceRateIsReached) {
  PioneerSwarm swarm;
  ParkOthers(swarm);
  swarm.PlaceRobot(0, 10.0, 10.0, 0.3);
  const double omega = 45 * kDeg;
  const Drive d = DriveRobot0(swarm, 0.0, omega, kTicks, kSteady);
  const Trajectory& t = d.trajectory;
  const std::vector<double> h = UnwrappedHeadings(t);
  const double rate = (h[kTicks - 1] - h[kSteady]) /
                      (t.frames[kTicks - 1].seconds - t.frames[kSteady].seconds);
  std::printf("in place: commanded 45 deg/s, measured %.3f deg/s (%+.2f %%), from the wheels %.3f "
              "deg/s\n",
              rate / kDeg, 100.0 * (rate / omega - 1.0), d.from_wheels.omega / kDeg);
  EXPECT_NEAR(rate, omega, 0.05 * omega);
  EXPECT_NEAR(d.from_wheels.omega, rate, 0.05 * omega);
  EXPECT_NEAR(d.from_wheels.v, 0.0, 0.01);
  EXPECT_NEAR(t.frames.back().swarm.x[0], 10.0, 0.05);
  EXPECT_NEAR(t.frames.back().swarm.y[0], 10.0, 0.05);
}

TEST(PioneerDrive, TurnWhileDrivingFollowsTheArc) {
  PioneerSwarm swarm;
  ParkOthers(swarm);
  swarm.PlaceRobot(0, 10.0, 8.0, 0.0);
  const double v = 0.5, omega = 45 * kDeg;
  const Drive d = DriveRobot0(swarm, v, omega, kTicks, kSteady);
  const Trajectory& t = d.trajectory;
  const std::vector<double> h = UnwrappedHeadings(t);
  const double rate = (h[kTicks - 1] - h[kSteady]) /
                      (t.frames[kTicks - 1].seconds - t.frames[kSteady].seconds);
  const double speed = PathSpeed(t, kSteady, kTicks - 1);
  std::printf("arc: commanded 0.5 m/s, 45 deg/s; measured %.4f m/s (%+.2f %%), %.3f deg/s "
              "(%+.2f %%); from the wheels %.4f m/s, %.3f deg/s\n",
              speed, 100.0 * (speed / v - 1.0), rate / kDeg, 100.0 * (rate / omega - 1.0),
              d.from_wheels.v, d.from_wheels.omega / kDeg);
  EXPECT_NEAR(rate, omega, 0.05 * omega);
  EXPECT_NEAR(speed, v, 0.05 * v);
  EXPECT_NEAR(d.from_wheels.v, speed, 0.05 * v);
  EXPECT_NEAR(d.from_wheels.omega, rate, 0.05 * omega);
}

// ---------------------------------------------------------------- sonars

TEST(PioneerSonar, ReadsWallDistancesWithinTwoCentimetres) {
  PioneerSwarm swarm;
  ParkOthers(swarm);
  struct Case {
    double x, y, heading;
    int sonar;
    double expected;  // along the sonar's axis, which faces the wall squarely
  };
  const auto& m = PioneerRobot::SonarMounts();
  // Sonar 3 (front, +10°) squarely at the wall y = 20: heading 80°.
  const double h3 = 80 * kDeg;
  const double y3 = 17.0 + std::sin(h3) * m[3].x + std::cos(h3) * m[3].y;
  // Sonar 0 (left side, +90°) at the wall x = 0: heading 90°.
  const double x0 = 1.2 + std::cos(kPi / 2) * m[0].x - std::sin(kPi / 2) * m[0].y;
  // Sonar 11 (rear, −170°) at the wall x = 20: heading 170°.
  const double h11 = 170 * kDeg;
  const double x11 = 16.5 + std::cos(h11) * m[11].x - std::sin(h11) * m[11].y;
  // Sonar 7 (right side, −90°) at the wall y = 0, between two parked robots.
  const std::vector<Case> cases = {
      {10.0, 17.0, h3, 3, 20.0 - y3},
      {1.2, 10.0, kPi / 2, 0, x0},
      {16.5, 10.0, h11, 11, 20.0 - x11},
      {11.0, 4.0, 0.0, 7, 4.0 - 0.136},
  };
  for (const Case& c : cases) {
    swarm.PlaceRobot(0, c.x, c.y, c.heading);
    const double reading = swarm.robot(0).Sonar(c.sonar);
    std::printf("sonar %d: expected %.4f m, read %.4f m (error %.1f mm)\n", c.sonar, c.expected,
                reading, 1000.0 * (reading - c.expected));
    EXPECT_NEAR(reading, c.expected, 0.02) << "sonar " << c.sonar;
  }
  // Nothing within 5 m of the centre but the parked robots behind: the front ring reads 5 m.
  swarm.PlaceRobot(0, 10.0, 10.0, kPi / 2);
  for (int k = 0; k < 8; ++k) EXPECT_EQ(swarm.robot(0).Sonar(k), PioneerRobot::kSonarRange);
  // Another robot 1 m ahead of sonar 3's axis is seen too.
  swarm.PlaceRobot(1, 10.0, 11.5, 0.0);
  EXPECT_LT(swarm.robot(0).Sonar(3), 1.5);
}

// ---------------------------------------------------------------- the boid controller

TEST(PioneerSwarm, SameSeedSameTrajectoryOtherSeedOther) {
  const Preset* pc1 = FindPreset(Presets(), "pioneer3dx", "PC1");
  ASSERT_NE(pc1, nullptr);
  PioneerSwarm a, b;
  a.Reset(7);
  b.Reset(7);
  const Trajectory ta = a.Run(pc1->params, 300);
  const Trajectory tb = b.Run(pc1->params, 300);
  ASSERT_EQ(ta.frames.size(), 300u);
  for (size_t k = 0; k < ta.frames.size(); ++k) {
    ASSERT_EQ(ta.frames[k].seconds, tb.frames[k].seconds);
    ASSERT_EQ(ta.frames[k].swarm.x, tb.frames[k].swarm.x) << "frame " << k;
    ASSERT_EQ(ta.frames[k].swarm.y, tb.frames[k].swarm.y) << "frame " << k;
    ASSERT_EQ(ta.frames[k].swarm.vx, tb.frames[k].swarm.vx) << "frame " << k;
    ASSERT_EQ(ta.frames[k].heading, tb.frames[k].heading) << "frame " << k;
  }
  // Reset on a used swarm rebuilds the same world.
  a.Reset(7);
  EXPECT_EQ(a.Run(pc1->params, 300).frames.back().swarm.x, ta.frames.back().swarm.x);
  b.Reset(8);
  EXPECT_NE(b.Run(pc1->params, 300).frames.back().swarm.x, ta.frames.back().swarm.x);
  // The clock runs on across Runs.
  EXPECT_DOUBLE_EQ(a.Run(pc1->params, 1).frames[0].seconds, 30.1);
}

// Mean polarisation and speed from 10 s to 60 s of a run from Reset(seed).
struct Order {
  double start = 0.0, polarisation = 0.0, speed = 0.0;
};

Order RunOrder(PioneerSwarm& swarm, const SwarmParams& p, uint64_t seed) {
  swarm.Reset(seed);
  const Trajectory t = swarm.Run(p, 600);
  Order o;
  o.start = Polarisation(t.frames.front());
  for (size_t k = 100; k < 600; ++k) {
    o.polarisation += Polarisation(t.frames[k]) / 500.0;
    for (size_t i = 0; i < 8; ++i) {
      o.speed += std::hypot(t.frames[k].swarm.vx[i], t.frames[k].swarm.vy[i]) / 4000.0;
    }
  }
  return o;
}

TEST(PioneerSwarm, StrongAlignmentPolarisesTheHeadings) {
  PioneerSwarm swarm;
  SwarmParams p;
  p[Param::kWs] = 1.0;
  p[Param::kWa] = 1.2;
  p[Param::kWc] = 0.05;
  p[Param::kVmax] = 1.0;
  p[Param::kVmin] = 0.2;
  p[Param::kRs] = 1.0;
  p[Param::kRc] = p[Param::kRa] = 20.0;
  p[Param::kPs] = p[Param::kPc] = p[Param::kPa] = 1.0;
  SwarmParams unaligned = p;
  unaligned[Param::kWa] = 0.0;
  for (uint64_t seed : {1, 2, 3}) {
    const Order aligned = RunOrder(swarm, p, seed);
    const Order control = RunOrder(swarm, unaligned, seed);
    std::printf("seed %d: polarisation %.3f at start, %.3f from 10 to 60 s (%.3f with Wa = 0); "
                "mean speed %.2f m/s\n",
                static_cast<int>(seed), aligned.start, aligned.polarisation, control.polarisation,
                aligned.speed);
    // Walls break the alignment up now and then, so it averages below 1.
    EXPECT_GT(aligned.polarisation, 0.65);
    EXPECT_GT(aligned.polarisation, aligned.start + 0.3);
    EXPECT_GT(aligned.polarisation, control.polarisation + 0.3);
    EXPECT_GT(aligned.speed, 0.5);
  }
}

// Ten simulated minutes of every Pioneer preset of the paper's Tables 1–2.
class PresetRun : public ::testing::TestWithParam<const char*> {};

TEST_P(PresetRun, NoRobotLeavesTheArenaInTenMinutes) {
  const Preset* preset = FindPreset(Presets(), "pioneer3dx", GetParam());
  ASSERT_NE(preset, nullptr);
  PioneerSwarm swarm;
  swarm.Reset(11);
  const auto start = std::chrono::steady_clock::now();
  const Trajectory t = swarm.Run(preset->params, 6000);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  double nearest_wall = 10.0, speed = 0.0;
  for (const TrajectoryFrame& f : t.frames) {
    for (size_t i = 0; i < f.swarm.size(); ++i) {
      nearest_wall = std::min({nearest_wall, f.swarm.x[i], 20.0 - f.swarm.x[i], f.swarm.y[i],
                               20.0 - f.swarm.y[i]});
      speed += std::hypot(f.swarm.vx[i], f.swarm.vy[i]);
    }
  }
  speed /= 6000.0 * 8.0;
  std::printf("%s: 600 s in %.2f s (%.0fx real time); nearest approach to a wall %.2f m, mean speed "
              "%.2f m/s\n",
              GetParam(), wall, 600.0 / wall, nearest_wall, speed);
  // The chassis reaches 0.19–0.28 m from its reference point: no robot even touches a wall.
  EXPECT_GT(nearest_wall, 0.3);
  EXPECT_GT(speed, 0.1);
  for (int i = 0; i < swarm.robot_count(); ++i) EXPECT_GT(swarm.robot(i).Uprightness(), 0.95);
}

// The deployment decides whether the paper's Pioneer presets can flock at all (issue 12): judged by
// the ground truth on 100-s runs, the lab deployment lets PC1 flock on every seed and keeps the
// alignment-free PR4–6 random, while spread over the whole arena with the hard wall push (the earlier
// deployment) not even PC1 does.
TEST(PioneerDeployment, TheLabDeploymentLetsPC1FlockWhereTheSpreadOneCannot) {
  GroundTruth judge = std::move(GroundTruth::For(PioneerPlatform())).value();
  auto collective_runs = [&](const PioneerSwarmOptions& options, const char* name) {
    PioneerSwarm swarm(options);
    int collective = 0;
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      swarm.Reset(seed);
      collective += judge.JudgeBehaviour(swarm.Run(FindPreset(Presets(), "pioneer3dx", name)->params, 1000)).collective;
    }
    return collective;
  };
  EXPECT_EQ(collective_runs({}, "PC1"), 3);
  for (const char* random : {"PR4", "PR5", "PR6"}) EXPECT_EQ(collective_runs({}, random), 0) << random;
  EXPECT_EQ(collective_runs(PioneerSwarmOptions::Spread(), "PC1"), 0);
}

TEST(PioneerSwarm, TheLabDeploymentStartsTheRobotsInItsSquare) {
  PioneerSwarm swarm;
  for (uint64_t seed = 0; seed < 5; ++seed) {
    swarm.Reset(seed);
    for (int i = 0; i < swarm.robot_count(); ++i) {
      EXPECT_GE(swarm.robot(i).State().x, 8.0 - 1e-9);
      EXPECT_LE(swarm.robot(i).State().x, 12.0 + 1e-9);
      EXPECT_GE(swarm.robot(i).State().y, 8.0 - 1e-9);
      EXPECT_LE(swarm.robot(i).State().y, 12.0 + 1e-9);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(PaperPresets, PresetRun,
                         ::testing::Values("PR1", "PR2", "PR3", "PR4", "PR5", "PR6", "PC1", "PC2",
                                           "PC3", "PC4", "PC5", "PC6"));

}  // namespace
}  // namespace comot
