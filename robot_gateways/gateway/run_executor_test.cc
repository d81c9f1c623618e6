// A RunJob on a real simulated swarm (the Sphero BOLT model): checked before any robot moves, run
// tick by tick in windows, stopped within one tick of a cancellation.
#include "robot_gateways/gateway/run_executor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "contract/types_conversion.h"
#include "robot_gateways/sphero/sphero_swarm.h"

namespace comot::gateway {
namespace {

using ::testing::HasSubstr;

// The Sphero simulation, counting what the executor asks of it.
class CountingSwarm : public SwarmPlatform {
 public:
  const PlatformDescription& description() const override { return swarm_.description(); }
  void Reset(uint64_t seed) override {
    ++resets;
    swarm_.Reset(seed);
  }
  Trajectory Run(const SwarmParams& params, int ticks) override {
    ticks_run += ticks;
    return swarm_.Run(params, ticks);
  }
  Status health() const override {
    return ticks_run >= lost_after_ticks ? Status::FailedPrecondition("SB-2 lost its Bluetooth link") : Status::Ok();
  }
  void Stop() override { ++stops; }
  int resets = 0;
  int ticks_run = 0;
  int stops = 0;
  int lost_after_ticks = 1 << 30;

 private:
  SpheroSwarm swarm_;
};

SwarmParams Flocking() {
  SwarmParams p;
  p.values = {0.5, 1.0, 0.5, 80, 60, 25, 100, 60, 1, 1, 1};
  return p;
}

v1::RunJob Job(const SwarmParams& params, double seconds) {
  v1::RunJob job;
  job.set_run_id("run-1");
  contract::ToProto(params, job.mutable_params());
  job.set_seconds(seconds);
  job.set_window_ticks(10);
  job.set_seed(7);
  job.set_reset(true);
  return job;
}

const RunPacing kMax{.speed = 0};

TEST(RunExecutor, RunsTheJobInWindowsOfItsTicks) {
  CountingSwarm swarm;
  std::vector<size_t> windows;
  // 20 s at the BOLT's 0.25 s tick: 80 ticks, eight windows of ten frames of three robots.
  const RunReport report = ExecuteRun(swarm, Job(Flocking(), 20.0), kMax, [] { return false; },
                                      [&](std::vector<TrajectoryFrame> frames) {
                                        windows.push_back(frames.size());
                                        EXPECT_EQ(frames.front().swarm.size(), 3u);
                                        return Status::Ok();
                                      });
  EXPECT_EQ(report.outcome, v1::RunResult::COMPLETED) << report.message;
  EXPECT_EQ(report.windows, 8);
  EXPECT_EQ(windows, std::vector<size_t>(8, 10));
  EXPECT_DOUBLE_EQ(report.robot_seconds, 20.0);
  EXPECT_EQ(swarm.resets, 1);
  EXPECT_EQ(swarm.ticks_run, 80);
}

TEST(RunExecutor, AShorterLastWindowIsKept) {
  CountingSwarm swarm;
  std::vector<size_t> windows;
  const RunReport report = ExecuteRun(swarm, Job(Flocking(), 3.75), kMax, [] { return false; },
                                      [&](std::vector<TrajectoryFrame> frames) {
                                        windows.push_back(frames.size());
                                        return Status::Ok();
                                      });
  EXPECT_EQ(report.outcome, v1::RunResult::COMPLETED);
  EXPECT_EQ(windows, (std::vector<size_t>{10, 5}));
}

TEST(RunExecutor, OutOfBoundsParametersFailNamingTheParameterBeforeAnyRobotMoves) {
  CountingSwarm swarm;
  SwarmParams bad = Flocking();
  bad.values[static_cast<int>(Param::kVmax)] = 1e6;
  int windows = 0;
  const RunReport report = ExecuteRun(swarm, Job(bad, 20.0), kMax, [] { return false; },
                                      [&](std::vector<TrajectoryFrame>) {
                                        ++windows;
                                        return Status::Ok();
                                      });
  EXPECT_EQ(report.outcome, v1::RunResult::FAILED);
  EXPECT_THAT(report.message, HasSubstr("Vmax"));
  EXPECT_EQ(swarm.resets, 0);
  EXPECT_EQ(swarm.ticks_run, 0);
  EXPECT_EQ(windows, 0);
}

TEST(RunExecutor, AParameterLeftOutOrANonsenseLengthFails) {
  CountingSwarm swarm;
  v1::RunJob job = Job(Flocking(), 20.0);
  job.mutable_params()->clear_pa();
  RunReport report = ExecuteRun(swarm, job, kMax, [] { return false; }, [](std::vector<TrajectoryFrame>) { return Status::Ok(); });
  EXPECT_EQ(report.outcome, v1::RunResult::FAILED);
  EXPECT_EQ(report.message, "params.pa is missing");
  report = ExecuteRun(swarm, Job(Flocking(), -1.0), kMax, [] { return false; },
                      [](std::vector<TrajectoryFrame>) { return Status::Ok(); });
  EXPECT_EQ(report.outcome, v1::RunResult::FAILED);
  EXPECT_THAT(report.message, HasSubstr("is not between one tick"));
  EXPECT_EQ(swarm.ticks_run, 0);
}

TEST(RunExecutor, ACancellationStopsTheRobotsWithinOneTick) {
  CountingSwarm swarm;
  int frames_kept = 0;
  const RunReport report = ExecuteRun(swarm, Job(Flocking(), 60.0), kMax, [&] { return swarm.ticks_run >= 23; },
                                      [&](std::vector<TrajectoryFrame> frames) {
                                        frames_kept += static_cast<int>(frames.size());
                                        return Status::Ok();
                                      });
  EXPECT_EQ(report.outcome, v1::RunResult::CANCELLED);
  EXPECT_EQ(swarm.ticks_run, 23);
  EXPECT_EQ(frames_kept, 23);  // the partial window happened on the robots: it is kept too
  EXPECT_EQ(report.windows, 3);
}

TEST(RunExecutor, AWindowTheGatewayCannotKeepFailsTheRun) {
  CountingSwarm swarm;
  const RunReport report = ExecuteRun(swarm, Job(Flocking(), 20.0), kMax, [] { return false; },
                                      [](std::vector<TrajectoryFrame>) { return Status::Cancelled("spool closed"); });
  EXPECT_EQ(report.outcome, v1::RunResult::FAILED);
  EXPECT_EQ(report.message, "spool closed");
  EXPECT_EQ(swarm.ticks_run, 10);
}

TEST(RunExecutor, ALostRobotFailsTheRunWithItsReasonAndStopsTheOthers) {
  CountingSwarm swarm;
  swarm.lost_after_ticks = 15;
  int frames_kept = 0;
  const RunReport report = ExecuteRun(swarm, Job(Flocking(), 20.0), kMax, [] { return false; },
                                      [&](std::vector<TrajectoryFrame> frames) {
                                        frames_kept += static_cast<int>(frames.size());
                                        return Status::Ok();
                                      });
  EXPECT_EQ(report.outcome, v1::RunResult::FAILED);
  EXPECT_THAT(report.message, HasSubstr("SB-2 lost its Bluetooth link"));
  EXPECT_THAT(report.message, HasSubstr("after 3.5"));  // 14 healthy ticks of 0.25 s
  EXPECT_EQ(frames_kept, 10);  // the window the loss fell into is not telemetry
  EXPECT_EQ(swarm.stops, 1);
}

TEST(RunExecutor, EveryEndingStopsTheRobots) {
  CountingSwarm swarm;
  ExecuteRun(swarm, Job(Flocking(), 2.5), kMax, [] { return false; }, [](std::vector<TrajectoryFrame>) { return Status::Ok(); });
  EXPECT_EQ(swarm.stops, 1);
  ExecuteRun(swarm, Job(Flocking(), 20.0), kMax, [&] { return swarm.ticks_run >= 12; },
             [](std::vector<TrajectoryFrame>) { return Status::Ok(); });
  EXPECT_EQ(swarm.stops, 2);
}

TEST(RunExecutor, WithoutResetTheSwarmContinuesWhereItIs) {
  CountingSwarm swarm;
  v1::RunJob job = Job(Flocking(), 2.5);
  job.set_reset(false);
  const RunReport report = ExecuteRun(swarm, job, kMax, [] { return false; }, [](std::vector<TrajectoryFrame>) { return Status::Ok(); });
  EXPECT_EQ(report.outcome, v1::RunResult::COMPLETED);
  EXPECT_EQ(swarm.resets, 0);
}

}  // namespace
}  // namespace comot::gateway
