// GatewaySession's rules for a run, without a transport: which streamed windows belong to the run in
// progress, what a run may report, and when a reported run completes.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <future>

#include "engine/common/status_test_util.h"
#include "server/core/core_test_support.h"
#include "server/core/gateway_hub.h"

namespace comot {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;
using Outcome = GatewayRunResult::Outcome;

class GatewaySessionTest : public CoreTest {
 protected:
  void SetUp() override {
    CoreTest::SetUp();
    Result<std::shared_ptr<GatewaySession>> registered =
        core().gateways().Register({"g1", std::string(kSphero), 3, 200, 200});
    ASSERT_TRUE(registered.ok()) << registered.status().message();
    session_ = *registered;
  }

  // Starts a run of the stored behaviour `name` and takes its job as the gateway would.
  RunJob StartRun(std::string_view name, std::function<bool()> cancelled = {}) {
    const BehaviourRecord behaviour = Behaviour(kSphero, name);
    RunJob job{"", "job-1", behaviour.id, behaviour.params, 8, 0.25, 3};
    runs_.push_back(std::async(std::launch::async, [this, job, cancelled] {
      return core().gateways().Run(kSphero, job, cancelled);
    }));
    std::optional<RunJob> taken = NextRunJob(*session_, 5s);
    EXPECT_TRUE(taken.has_value());
    return taken.value_or(RunJob{});
  }

  // A window of `frames` ticks of SC1 from this gateway, tagged by neither behaviour nor parameters.
  TelemetryWindowInput Window(std::int64_t sequence, int frames = 4) {
    TelemetryWindowInput window;
    window.gateway_id = "g1";
    window.sequence = sequence;
    window.platform = std::string(kSphero);
    window.frames = RecordSphero(Behaviour(kSphero, "SC1").params, frames, static_cast<std::uint64_t>(sequence)).frames;
    return window;
  }

  std::vector<WindowReceipt> Store(std::vector<TelemetryWindowInput> windows) {
    return session_->StoreWindows(std::move(windows), core().telemetry());
  }

  Result<Trajectory> Outcome(size_t run = 0) {
    EXPECT_EQ(runs_.at(run).wait_for(10s), std::future_status::ready);
    return runs_.at(run).get();
  }

  std::shared_ptr<GatewaySession> session_;
  std::vector<std::future<Result<Trajectory>>> runs_;
};

TEST_F(GatewaySessionTest, WindowsOfTheRunAreFiledUnderItsBehaviourAndComplete) {
  const RunJob job = StartRun("SC1");
  std::vector<TelemetryWindowInput> windows = {Window(1), Window(2), Window(3), Window(4)};
  windows[1].params = job.params;                                 // names the run by its parameters
  windows[2].params = Behaviour(kSphero, "SR1").params;           // another configuration
  windows[3].behaviour_id = Behaviour(kSphero, "SR2").id;         // another stored behaviour
  const std::vector<WindowReceipt> receipts = Store(windows);
  ASSERT_EQ(receipts.size(), 4u);
  for (const WindowReceipt& receipt : receipts) {
    ASSERT_EQ(receipt.outcome, WindowOutcome::kAccepted) << receipt.rejection.message();
  }
  EXPECT_EQ(receipts[0].behaviour_id, job.behaviour_id);
  EXPECT_EQ(receipts[1].behaviour_id, job.behaviour_id);
  EXPECT_EQ(receipts[2].behaviour_id, Behaviour(kSphero, "SR1").id);
  EXPECT_EQ(receipts[3].behaviour_id, Behaviour(kSphero, "SR2").id);

  COMOT_EXPECT_OK(session_->ReportRun({job.run_id, Outcome::kCompleted, "", 1, 2}));
  Result<Trajectory> run = Outcome();
  ASSERT_TRUE(run.ok()) << run.status().message();
  ASSERT_EQ(run->frames.size(), 8u);  // windows 1 and 2, in sequence order
  EXPECT_EQ(run->frames[4].swarm.x, windows[1].frames[0].swarm.x);
}

TEST_F(GatewaySessionTest, AWindowOfAnotherGatewayIsRejectedAndNotStored) {
  StartRun("SC1");
  TelemetryWindowInput forged = Window(1);
  forged.gateway_id = "g2";
  const std::vector<WindowReceipt> receipts = Store({forged, Window(2)});
  EXPECT_EQ(receipts[0].outcome, WindowOutcome::kRejected);
  EXPECT_THAT(receipts[0].rejection.message(), HasSubstr("gateway_id 'g2' is not the id this connection registered"));
  EXPECT_EQ(receipts[1].outcome, WindowOutcome::kAccepted);
  Result<std::optional<std::int64_t>> forged_last = core().telemetry().LastSequence("g2");
  ASSERT_TRUE(forged_last.ok());
  EXPECT_FALSE(forged_last->has_value());
}

TEST_F(GatewaySessionTest, ACompletedRunWithAMissingWindowFailsNamingIt) {
  const RunJob job = StartRun("SC1");
  Store({Window(1), Window(2)});
  COMOT_EXPECT_OK(session_->ReportRun({job.run_id, Outcome::kCompleted, "", 1, 3}));
  const Status failed = Outcome().status();
  EXPECT_EQ(failed.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(failed.message(), HasSubstr("window 3 of the run was not received and stored on this connection"));
}

TEST_F(GatewaySessionTest, ACompletedRunWithoutWindowsFails) {
  const RunJob job = StartRun("SC1");
  COMOT_EXPECT_OK(session_->ReportRun({job.run_id, Outcome::kCompleted, "", 0, 0}));
  EXPECT_THAT(Outcome().status().message(), HasSubstr("the run reported no windows"));
}

TEST_F(GatewaySessionTest, CancelledAndFailedResultsFailTheRunWithTheReason) {
  RunJob job = StartRun("SC1");
  Store({Window(1)});
  COMOT_EXPECT_OK(session_->ReportRun({job.run_id, Outcome::kCancelled, "", 1, 1}));
  EXPECT_THAT(Outcome(0).status().message(), HasSubstr("cancelled by the gateway"));

  job = StartRun("SC1");
  COMOT_EXPECT_OK(session_->ReportRun({job.run_id, Outcome::kFailed, "robot 2 lost its link", 0, 0}));
  EXPECT_THAT(Outcome(1).status().message(), HasSubstr("robot 2 lost its link"));
}

TEST_F(GatewaySessionTest, ARunKeepsAtMostTheFrameCap) {
  const RunJob job = StartRun("SC1");
  std::vector<WindowReceipt> receipts = Store({Window(1, kMaxWindowFrames - 10), Window(2, 20)});
  ASSERT_EQ(receipts[1].outcome, WindowOutcome::kAccepted);  // stored as telemetry all the same
  COMOT_EXPECT_OK(session_->ReportRun({job.run_id, Outcome::kCompleted, "", 1, 2}));
  EXPECT_THAT(Outcome().status().message(), HasSubstr("window 2 of the run was not received"));
}

TEST_F(GatewaySessionTest, TheResultOfAnOlderRunLeavesTheRunInProgressAlone) {
  std::atomic<bool> give_up{false};
  const RunJob first = StartRun("SC1", [&] { return give_up.load(); });
  give_up = true;
  ASSERT_EQ(runs_[0].wait_for(5s), std::future_status::ready);
  std::optional<GatewayCommand> stop = session_->NextCommand(5s);
  ASSERT_TRUE(stop && std::holds_alternative<RunCancellation>(*stop));

  const RunJob second = StartRun("SR1");
  Store({Window(1)});  // the second run's: filed under SR1
  EXPECT_EQ(session_->ReportRun({first.run_id, Outcome::kCancelled, "", 0, 0}).code(), Status::Code::kNotFound);
  COMOT_EXPECT_OK(session_->ReportRun({second.run_id, Outcome::kCompleted, "", 1, 1}));
  Result<Trajectory> run = Outcome(1);
  ASSERT_TRUE(run.ok()) << run.status().message();
  EXPECT_EQ(run->frames.size(), 4u);
}

TEST_F(GatewaySessionTest, AResultForARunNotInProgressFailsIt) {
  const RunJob job = StartRun("SC1");
  Store({Window(1)});
  COMOT_EXPECT_OK(session_->ReportRun({job.run_id, Outcome::kCancelled, "", 1, 1}));
  (void)Outcome();
  EXPECT_EQ(session_->ReportRun({job.run_id, Outcome::kCompleted, "", 1, 1}).code(), Status::Code::kNotFound);
}

}  // namespace
}  // namespace comot
