// TelemetryIngestor: windows filed under behaviours by id or by parameters, idempotent retries,
// every rejection naming its field and changing nothing, and batches that isolate bad windows.
#include "server/core/telemetry_ingestor.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <mutex>

#include "server/core/core_test_support.h"
#include "server/core/stored_frames.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

class CountingObserver : public CoreObserver {
 public:
  void OnWindowIngested(WindowOutcome outcome, int window_frames, int) override {
    std::lock_guard lock(mutex_);
    ++windows[static_cast<int>(outcome)];
    frames += window_frames;
  }
  std::mutex mutex_;
  int windows[3] = {0, 0, 0};
  int frames = 0;
};

class TelemetryTest : public CoreTest {
 protected:
  void SetUp() override {
    ServiceCoreOptions options;
    options.observer = &observer_;
    Restart(options);
  }

  // What a rejection must leave alone.
  struct Counts {
    size_t behaviours;
    std::int64_t windows;
    bool operator==(const Counts&) const = default;
  };
  Counts Now() {
    return {core().platforms().ListBehaviours(kSphero)->size(), core().platforms().GetPlatform(kSphero)->window_count};
  }

  CountingObserver observer_;
};

TEST_F(TelemetryTest, AWindowIsStoredUnderItsBehaviourAndDecodesToItsFrames) {
  const TelemetryWindowInput window = PresetWindow("SC1", 7);
  Result<WindowReceipt> receipt = core().telemetry().IngestWindow(window);
  ASSERT_TRUE(receipt.ok()) << receipt.status().message();
  EXPECT_EQ(receipt->outcome, WindowOutcome::kAccepted);
  EXPECT_EQ(receipt->behaviour_id, *window.behaviour_id);
  EXPECT_EQ(receipt->sequence, 7);

  Result<std::vector<TelemetryWindow>> stored = store().ListWindows(kSphero, *window.behaviour_id);
  ASSERT_TRUE(stored.ok());
  ASSERT_EQ(stored->size(), 1u);
  EXPECT_EQ((*stored)[0].tick_seconds, 0.25);  // the platform's, as the window gave none
  EXPECT_FALSE((*stored)[0].label.has_value());
  Result<Trajectory> decoded = DecodeWindowTrajectory((*stored)[0]);
  ASSERT_TRUE(decoded.ok());
  ASSERT_EQ(decoded->frames.size(), window.frames.size());
  EXPECT_EQ(decoded->frames[5].seconds, window.frames[5].seconds);
  EXPECT_FLOAT_EQ(static_cast<float>(decoded->frames[5].swarm.vx[2]), static_cast<float>(window.frames[5].swarm.vx[2]));
  EXPECT_EQ(*core().telemetry().LastSequence("recorder"), 7);
  EXPECT_EQ(observer_.windows[static_cast<int>(WindowOutcome::kAccepted)], 1);
  EXPECT_EQ(observer_.frames, kTestTicks);
}

TEST_F(TelemetryTest, ARetryIsADuplicateStoredOnceAndAReusedSequenceIsRefused) {
  const TelemetryWindowInput window = PresetWindow("SR2", 1);
  const Result<WindowReceipt> first = core().telemetry().IngestWindow(window);
  const Result<WindowReceipt> retry = core().telemetry().IngestWindow(window);
  ASSERT_TRUE(first.ok() && retry.ok());
  EXPECT_EQ(retry->outcome, WindowOutcome::kDuplicate);
  EXPECT_EQ(retry->window_id, first->window_id);
  const Counts before = Now();
  EXPECT_EQ(before.windows, 1);

  TelemetryWindowInput other = PresetWindow("SR2", 1, /*seed=*/99);
  const Status reused = core().telemetry().IngestWindow(other).status();
  EXPECT_EQ(reused.code(), Status::Code::kAlreadyExists);
  EXPECT_THAT(reused.message(), HasSubstr("sequence 1"));
  EXPECT_EQ(Now(), before);
}

TEST_F(TelemetryTest, WindowsNamedByParametersFindOrCreateTheirBehaviour) {
  // The parameters of a preset file the window under that preset.
  TelemetryWindowInput by_params = PresetWindow("SR3", 1);
  by_params.params = Behaviour(kSphero, "SR3").params;
  by_params.behaviour_id.reset();
  Result<WindowReceipt> filed = core().telemetry().IngestWindow(by_params);
  ASSERT_TRUE(filed.ok()) << filed.status().message();
  EXPECT_EQ(filed->behaviour_id, Behaviour(kSphero, "SR3").id);

  // New parameters create one telemetry behaviour, labelled by the first window, reused afterwards.
  SwarmParams fresh = *by_params.params;
  fresh[Param::kWa] = 1.25;
  TelemetryWindowInput novel = by_params;
  novel.params = fresh;
  novel.label = "collective";
  novel.sequence = 2;
  Result<WindowReceipt> created = core().telemetry().IngestWindow(novel);
  ASSERT_TRUE(created.ok()) << created.status().message();
  Result<BehaviourRecord> behaviour = store().GetBehaviour(created->behaviour_id);
  ASSERT_TRUE(behaviour.ok());
  EXPECT_EQ(behaviour->origin, "telemetry");
  EXPECT_EQ(behaviour->label, "collective");
  EXPECT_EQ(behaviour->params, fresh);
  EXPECT_THAT(behaviour->name, HasSubstr("telemetry-"));

  novel.sequence = 3;
  novel.label = "random";
  EXPECT_EQ(core().telemetry().IngestWindow(novel)->behaviour_id, created->behaviour_id);
  EXPECT_EQ(store().GetBehaviour(created->behaviour_id)->label, "collective");
  const Result<WindowReceipt> retry = core().telemetry().IngestWindow(novel);
  EXPECT_EQ(retry->outcome, WindowOutcome::kDuplicate);
  EXPECT_EQ(retry->behaviour_id, created->behaviour_id);
  EXPECT_EQ(Now().behaviours, 13u);
}

TEST_F(TelemetryTest, EveryRejectionNamesItsFieldAndChangesNothing) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    std::string what;
    std::function<void(TelemetryWindowInput&)> edit;
    Status::Code code;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"unknown platform", [](auto& w) { w.platform = "roomba"; }, Status::Code::kNotFound, "platform 'roomba'"},
      {"gateway id", [](auto& w) { w.gateway_id = "two words"; }, Status::Code::kInvalidArgument, "gateway_id"},
      {"sequence 0", [](auto& w) { w.sequence = 0; }, Status::Code::kInvalidArgument,
       "sequence must be at least 1 (a sender numbers its windows 1, 2, …), got 0"},
      {"negative sequence", [](auto& w) { w.sequence = -1; }, Status::Code::kInvalidArgument,
       "sequence must be at least 1"},
      {"no behaviour", [](auto& w) { w.behaviour_id.reset(); }, Status::Code::kInvalidArgument,
       "behaviour_id or params"},
      {"both", [&](auto& w) { w.params = Behaviour(kSphero, "SR1").params; }, Status::Code::kInvalidArgument,
       "not both"},
      {"out of bounds",
       [&](auto& w) {
         w.behaviour_id.reset();
         w.params = Behaviour(kSphero, "SR1").params;
         (*w.params)[Param::kVmax] = 300;
       },
       Status::Code::kInvalidArgument, "params: Vmax = 300 is outside [20, 255]"},
      {"unknown behaviour", [](auto& w) { w.behaviour_id = 4242; }, Status::Code::kNotFound, "behaviour_id 4242"},
      {"label", [](auto& w) { w.label = "swarming"; }, Status::Code::kInvalidArgument, "label 'swarming'"},
      {"tick", [](auto& w) { w.tick_seconds = -0.25; }, Status::Code::kInvalidArgument, "tick_seconds"},
      {"empty", [](auto& w) { w.frames.clear(); }, Status::Code::kInvalidArgument, "frames must hold at least one"},
      {"robot count", [](auto& w) { w.frames[1].swarm.Resize(2); }, Status::Code::kInvalidArgument,
       "frames[1].robots has 2 entries, platform spherobolt has 3 agents"},
      {"ragged frame", [](auto& w) { w.frames[3].swarm.vy.pop_back(); }, Status::Code::kInvalidArgument,
       "frames[3] has x, y, vx, vy of different lengths"},
      {"non-finite", [nan](auto& w) { w.frames[2].swarm.vx[1] = nan; }, Status::Code::kInvalidArgument,
       "frames[2].robots[1].vx is not a finite number"},
      {"beyond float32", [](auto& w) { w.frames[0].swarm.y[0] = 1e300; }, Status::Code::kInvalidArgument,
       "frames[0].robots[0].y"},
      {"timestamp", [nan](auto& w) { w.frames[4].seconds = nan; }, Status::Code::kInvalidArgument, "frames[4].seconds"},
      {"too many frames", [](auto& w) { w.frames.resize(kMaxWindowFrames + 1, w.frames[0]); },
       Status::Code::kInvalidArgument, "more than the 4096 a window may hold"},
      {"too many robots", [](auto& w) { w.frames[0].swarm.Resize(65); }, Status::Code::kInvalidArgument,
       "frames[0] has 65 robots, more than the 64"},
  };
  const Counts before = Now();
  for (const Case& c : cases) {
    TelemetryWindowInput window = PresetWindow("SR1", 1);
    c.edit(window);
    const Status s = core().telemetry().IngestWindow(window).status();
    EXPECT_EQ(s.code(), c.code) << c.what << ": " << s.message();
    EXPECT_THAT(s.message(), HasSubstr(c.message)) << c.what;
    EXPECT_EQ(Now(), before) << c.what;
  }
  EXPECT_EQ(observer_.windows[static_cast<int>(WindowOutcome::kRejected)], static_cast<int>(cases.size()));
  EXPECT_FALSE(core().telemetry().LastSequence("recorder")->has_value());
}

// The limits at their boundaries: 4096 frames is a window, 4097 is not; 64 robots fit 4064 frames in
// 4 MiB (16 bytes per robot and 8 per frame), not one more.
TEST_F(TelemetryTest, WindowLimitsHoldExactlyAtTheirBoundaries) {
  TelemetryWindowInput longest = PresetWindow("SR1", 1);
  longest.frames.resize(kMaxWindowFrames, longest.frames[0]);
  const Result<WindowReceipt> stored = core().telemetry().IngestWindow(longest);
  ASSERT_TRUE(stored.ok()) << stored.status().message();
  EXPECT_EQ(stored->outcome, WindowOutcome::kAccepted);
  TelemetryWindowInput too_long = PresetWindow("SR1", 2);
  too_long.frames.resize(kMaxWindowFrames + 1, too_long.frames[0]);
  EXPECT_THAT(core().telemetry().IngestWindow(too_long).status().message(),
              HasSubstr("frames has 4097 frames, more than the 4096 a window may hold"));

  PlatformDescription big = SpheroPlatform();
  big.name = "big";
  big.agent_count = kMaxWindowRobots;
  ASSERT_TRUE(core().platforms().CreatePlatform(big).ok());
  TelemetryWindowInput widest = PresetWindow("SR1", 3);
  widest.platform = "big";
  widest.behaviour_id.reset();
  widest.params = Behaviour(kSphero, "SR1").params;
  TrajectoryFrame frame;
  frame.swarm.Resize(kMaxWindowRobots);
  widest.frames.assign(4064, frame);
  EXPECT_TRUE(core().telemetry().IngestWindow(widest).ok());
  widest.sequence = 4;
  widest.frames.push_back(frame);
  EXPECT_THAT(core().telemetry().IngestWindow(widest).status().message(),
              HasSubstr("frames would take 4195080 bytes stored, more than the 4 MiB a window may hold"));
}

TEST_F(TelemetryTest, ABatchStoresItsGoodWindowsWhateverElseItHolds) {
  const TelemetryWindowInput good1 = PresetWindow("SR1", 1);
  const TelemetryWindowInput good2 = PresetWindow("SR2", 2);
  TelemetryWindowInput invalid = PresetWindow("SR3", 3);
  invalid.frames[0].swarm.x[0] = std::numeric_limits<double>::infinity();
  std::vector<TelemetryWindowInput> batch = {good1, invalid, good2};
  std::vector<WindowReceipt> receipts = core().telemetry().IngestBatch(batch);
  ASSERT_EQ(receipts.size(), 3u);
  EXPECT_EQ(receipts[0].outcome, WindowOutcome::kAccepted);
  EXPECT_EQ(receipts[1].outcome, WindowOutcome::kRejected);
  EXPECT_THAT(receipts[1].rejection.message(), HasSubstr("frames[0].robots[0].x"));
  EXPECT_EQ(receipts[1].sequence, 3);
  EXPECT_EQ(receipts[2].outcome, WindowOutcome::kAccepted);
  EXPECT_EQ(Now().windows, 2);

  // A window the store refuses (a reused sequence) makes the batch fall back to one transaction per
  // window: the rest are still stored, the retry is still a duplicate.
  TelemetryWindowInput reused = PresetWindow("SR4", 2, /*seed=*/7);
  TelemetryWindowInput params_window = PresetWindow("SR5", 5);
  params_window.behaviour_id.reset();
  params_window.params = Behaviour(kSphero, "SR5").params;
  (*params_window.params)[Param::kPa] = 0.5;
  // A window named by new parameters but refused by the store must not leave its behaviour behind.
  TelemetryWindowInput reused_params = params_window;
  (*reused_params.params)[Param::kPa] = 0.75;
  reused_params.sequence = 1;
  batch = {good1, reused, reused_params, PresetWindow("SR4", 4), params_window};
  receipts = core().telemetry().IngestBatch(batch);
  EXPECT_EQ(receipts[0].outcome, WindowOutcome::kDuplicate);
  EXPECT_EQ(receipts[1].outcome, WindowOutcome::kRejected);
  EXPECT_EQ(receipts[1].rejection.code(), Status::Code::kAlreadyExists);
  EXPECT_EQ(receipts[2].rejection.code(), Status::Code::kAlreadyExists);
  EXPECT_EQ(receipts[3].outcome, WindowOutcome::kAccepted);
  EXPECT_EQ(receipts[4].outcome, WindowOutcome::kAccepted);
  EXPECT_EQ(Now().windows, 4);
  EXPECT_EQ(Now().behaviours, 13u);  // the accepted parameter window's new behaviour, once
  EXPECT_EQ(*core().telemetry().LastSequence("recorder"), 5);
}

}  // namespace
}  // namespace comot
