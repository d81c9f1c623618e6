// Telemetry ingestion: idempotency on (gateway id, sequence), batches, validation, concurrency.
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "storage/frames_codec.h"
#include "storage/store.h"
#include "storage/store_test_support.h"

namespace comot {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

class TelemetryTest : public StoreTest {
 protected:
  void SetUp() override {
    StoreTest::SetUp();
    CreatePlatform("pioneer3dx");
    CreatePlatform("spherobolt");
  }

  std::int64_t Count(const std::string& platform = "pioneer3dx") {
    Result<std::int64_t> count = store().CountWindows(platform);
    EXPECT_TRUE(count.ok()) << count.status().message();
    return count.ok() ? *count : -1;
  }
};

TEST_F(TelemetryTest, ARetriedWindowIsAcknowledgedAndStoredOnce) {
  const TelemetryWindow window = TestWindow("pioneer3dx", "gw-1", 0);
  Result<WindowAck> first = store().InsertWindow(window);
  ASSERT_TRUE(first.ok()) << first.status().message();
  EXPECT_TRUE(first->newly_stored);

  now_ms_ += 5000;
  Result<WindowAck> retry = store().InsertWindow(window);
  ASSERT_TRUE(retry.ok()) << retry.status().message();
  EXPECT_FALSE(retry->newly_stored);
  EXPECT_EQ(retry->window_id, first->window_id);
  EXPECT_EQ(Count(), 1);
  Result<std::vector<TelemetryWindow>> windows = store().ListWindows("pioneer3dx");
  ASSERT_TRUE(windows.ok());
  EXPECT_EQ((*windows)[0].received_at_ms, now_ms_.load() - 5000);  // the original is kept
}

TEST_F(TelemetryTest, ReusingASequenceForOtherDataIsAlreadyExists) {
  ASSERT_TRUE(store().InsertWindow(TestWindow("pioneer3dx", "gw-1", 4)).ok());

  Result<WindowAck> other_frames = store().InsertWindow(TestWindow("pioneer3dx", "gw-1", 4, 3, 4, 9.0f));
  EXPECT_EQ(other_frames.status().code(), Status::Code::kAlreadyExists);
  EXPECT_THAT(other_frames.status().message(), HasSubstr("gateway 'gw-1' already sent sequence 4"));
  EXPECT_THAT(other_frames.status().message(), HasSubstr("frames_blob"));

  TelemetryWindow other_label = TestWindow("pioneer3dx", "gw-1", 4);
  other_label.label = "collective";
  EXPECT_THAT(store().InsertWindow(other_label).status().message(), HasSubstr("different label"));
  EXPECT_THAT(store().InsertWindow(TestWindow("spherobolt", "gw-1", 4)).status().message(),
              HasSubstr("different platform"));

  EXPECT_EQ(Count(), 1);
  EXPECT_EQ((*store().ListWindows("pioneer3dx"))[0].frames_blob, TestWindow("pioneer3dx", "gw-1", 4).frames_blob);
  // The same sequence from another gateway is another window.
  EXPECT_TRUE(store().InsertWindow(TestWindow("pioneer3dx", "gw-2", 4, 3, 4, 9.0f))->newly_stored);
  EXPECT_EQ(Count(), 2);
}

TEST_F(TelemetryTest, ABatchWithOneBadWindowStoresNothing) {
  std::vector<TelemetryWindow> batch = {TestWindow("pioneer3dx", "gw-1", 0), TestWindow("pioneer3dx", "gw-1", 1),
                                        TestWindow("pioneer3dx", "gw-1", 2)};
  batch[2].robots = 5;  // blob holds 3 robots
  Result<std::vector<WindowAck>> rejected = store().InsertWindows(batch);
  ASSERT_FALSE(rejected.ok());
  EXPECT_EQ(rejected.status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(rejected.status().message(), HasSubstr("window 2 (gateway 'gw-1', sequence 2)"));
  EXPECT_THAT(rejected.status().message(), HasSubstr("5 robots"));
  EXPECT_EQ(Count(), 0);
  EXPECT_FALSE(store().LastSequence("gw-1")->has_value());

  batch[2].robots = 3;
  Result<std::vector<WindowAck>> accepted = store().InsertWindows(batch);
  ASSERT_TRUE(accepted.ok()) << accepted.status().message();
  ASSERT_EQ(accepted->size(), 3u);
  for (const WindowAck& ack : *accepted) EXPECT_TRUE(ack.newly_stored);
  EXPECT_EQ(Count(), 3);
}

TEST_F(TelemetryTest, ABatchMayRepeatStoredWindowsButNotContradictThem) {
  ASSERT_TRUE(store().InsertWindow(TestWindow("pioneer3dx", "gw-1", 0)).ok());
  // A gateway resending its buffer after reconnecting: the first window is already stored.
  Result<std::vector<WindowAck>> resent = store().InsertWindows(
      {TestWindow("pioneer3dx", "gw-1", 0), TestWindow("pioneer3dx", "gw-1", 1), TestWindow("pioneer3dx", "gw-1", 1)});
  ASSERT_TRUE(resent.ok()) << resent.status().message();
  EXPECT_FALSE((*resent)[0].newly_stored);
  EXPECT_TRUE((*resent)[1].newly_stored);
  EXPECT_FALSE((*resent)[2].newly_stored);  // repeated within the batch
  EXPECT_EQ((*resent)[2].window_id, (*resent)[1].window_id);
  EXPECT_EQ(Count(), 2);

  Result<std::vector<WindowAck>> contradicting = store().InsertWindows(
      {TestWindow("pioneer3dx", "gw-1", 2), TestWindow("pioneer3dx", "gw-1", 0, 3, 4, 1.0f)});
  EXPECT_EQ(contradicting.status().code(), Status::Code::kAlreadyExists);
  EXPECT_EQ(Count(), 2);  // window 2 of that batch was rolled back
}

TEST_F(TelemetryTest, InvalidWindowsAreRejectedNamingTheField) {
  Result<BehaviourRecord> sphero_behaviour =
      store().AddBehaviour({0, "spherobolt", "SC1", "preset", "collective", TestParams(), 0});
  ASSERT_TRUE(sphero_behaviour.ok());
  const TelemetryWindow good = TestWindow("pioneer3dx", "gw-1", 0);
  const auto expect_rejected = [&](TelemetryWindow window, Status::Code code, const std::string& fragment) {
    const Status status = store().InsertWindow(window).status();
    EXPECT_EQ(status.code(), code) << status.message();
    EXPECT_THAT(status.message(), HasSubstr(fragment));
  };
  TelemetryWindow bad = good;
  bad.gateway_id = "";
  expect_rejected(bad, Status::Code::kInvalidArgument, "gateway_id");
  bad = good;
  bad.sequence = -1;
  expect_rejected(bad, Status::Code::kInvalidArgument, "sequence must not be negative");
  bad = good;
  bad.tick_seconds = 0.0;
  expect_rejected(bad, Status::Code::kInvalidArgument, "tick_seconds");
  bad = good;
  bad.label = "unlabelled";
  expect_rejected(bad, Status::Code::kInvalidArgument, "label 'unlabelled' must be one of random, collective");
  bad = good;
  bad.frames = 5;
  expect_rejected(bad, Status::Code::kInvalidArgument, "frames_blob has 192 bytes, but 3 robots × 5 frames");
  bad = good;
  bad.frames_blob.pop_back();
  expect_rejected(bad, Status::Code::kInvalidArgument, "frames_blob");
  bad = good;
  bad.robots = 0;
  expect_rejected(bad, Status::Code::kInvalidArgument, "robots must be positive");
  bad = good;
  bad.platform = "roomba";
  expect_rejected(bad, Status::Code::kNotFound, "platform 'roomba' not found");
  bad = good;
  bad.behaviour_id = sphero_behaviour->id + 1000;
  expect_rejected(bad, Status::Code::kNotFound, "behaviour_id");
  bad = good;
  bad.behaviour_id = sphero_behaviour->id;
  expect_rejected(bad, Status::Code::kInvalidArgument, "belongs to platform 'spherobolt', not 'pioneer3dx'");
  EXPECT_EQ(Count(), 0);
}

TEST_F(TelemetryTest, FramesRoundTripThroughTheStoreExactly) {
  std::vector<SwarmFrame> frames(2);
  for (SwarmFrame& frame : frames) frame.Resize(2);
  frames[0].x = {1.25, -3.5};
  frames[0].y = {static_cast<double>(0.3f), 1e-3f};
  frames[0].vx = {0.5, 0.25};
  frames[0].vy = {-0.75, 8.0};
  frames[1].x = {19.999998092651367, 0.0};
  frames[1].y = {2.0, 4.0};
  frames[1].vx = {-1.0, 1.0};
  frames[1].vy = {0.125, -0.125};
  const std::vector<double> seconds = {12.1, 12.2};
  Result<std::vector<std::uint8_t>> blob = EncodeFrames(frames, seconds);
  ASSERT_TRUE(blob.ok());
  TelemetryWindow window = TestWindow("pioneer3dx", "gw-1", 0);
  window.robots = 2;
  window.frames = 2;
  window.frames_blob = *blob;
  ASSERT_TRUE(store().InsertWindow(window).ok());
  Reopen();

  Result<std::vector<TelemetryWindow>> stored = store().ListWindows("pioneer3dx");
  ASSERT_TRUE(stored.ok());
  ASSERT_EQ(stored->size(), 1u);
  Result<DecodedFrames> decoded = DecodeFrames((*stored)[0].frames_blob, 2, 2);
  ASSERT_TRUE(decoded.ok()) << decoded.status().message();
  for (std::size_t f = 0; f < 2; ++f) {
    EXPECT_EQ(decoded->frames[f].x, frames[f].x);
    EXPECT_EQ(decoded->frames[f].y, frames[f].y);
    EXPECT_EQ(decoded->frames[f].vx, frames[f].vx);
    EXPECT_EQ(decoded->frames[f].vy, frames[f].vy);
  }
  EXPECT_EQ(decoded->seconds, seconds);
}

TEST_F(TelemetryTest, WindowsAreListedAndCountedPerPlatformAndBehaviour) {
  Result<BehaviourRecord> pr1 = store().AddBehaviour({0, "pioneer3dx", "PR1", "preset", "random", TestParams(), 0});
  Result<BehaviourRecord> pc1 =
      store().AddBehaviour({0, "pioneer3dx", "PC1", "preset", "collective", TestParams(), 0});
  ASSERT_TRUE(pr1.ok() && pc1.ok());
  for (std::int64_t s = 0; s < 5; ++s) {
    TelemetryWindow window = TestWindow("pioneer3dx", "gw-1", s);
    window.behaviour_id = s < 3 ? pr1->id : pc1->id;
    ASSERT_TRUE(store().InsertWindow(window).ok());
  }
  ASSERT_TRUE(store().InsertWindow(TestWindow("pioneer3dx", "gw-1", 5)).ok());  // no behaviour
  ASSERT_TRUE(store().InsertWindow(TestWindow("spherobolt", "gw-2", 0)).ok());

  EXPECT_EQ(Count("pioneer3dx"), 6);
  EXPECT_EQ(Count("spherobolt"), 1);
  EXPECT_EQ(*store().CountWindows("pioneer3dx", pr1->id), 3);
  EXPECT_EQ(*store().CountWindows("pioneer3dx", pc1->id), 2);
  Result<std::vector<TelemetryWindow>> collective = store().ListWindows("pioneer3dx", pc1->id);
  ASSERT_TRUE(collective.ok());
  ASSERT_EQ(collective->size(), 2u);
  EXPECT_EQ((*collective)[0].sequence, 3);
  EXPECT_EQ((*collective)[1].sequence, 4);
  Result<std::vector<TelemetryWindow>> all = store().ListWindows("pioneer3dx");
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 6u);
  for (std::size_t i = 0; i < all->size(); ++i) EXPECT_EQ((*all)[i].sequence, static_cast<std::int64_t>(i));
  EXPECT_EQ(store().CountWindows("roomba").status().code(), Status::Code::kNotFound);
}

// The counters the platform and behaviour listings read are kept by triggers; they must equal a
// real count after stores, retries, refused batches and deletions by another connection.
TEST_F(TelemetryTest, StoredWindowCountsFollowEveryInsertRetryRefusalAndDeletion) {
  Result<BehaviourRecord> pr1 = store().AddBehaviour({0, "pioneer3dx", "PR1", "preset", "random", TestParams(), 0});
  Result<BehaviourRecord> pu1 =
      store().AddBehaviour({0, "pioneer3dx", "PU1", "telemetry", "unlabelled", TestParams(0.2), 0});
  ASSERT_TRUE(pr1.ok() && pu1.ok());
  const auto expect_counts_match = [&](const char* when) {
    Result<PlatformRecord> platform = store().GetPlatform("pioneer3dx");
    ASSERT_TRUE(platform.ok());
    EXPECT_EQ(platform->window_count, Count()) << when;
    Result<std::vector<BehaviourRecord>> behaviours = store().ListBehaviours("pioneer3dx");
    ASSERT_TRUE(behaviours.ok());
    for (const BehaviourRecord& b : *behaviours) {
      EXPECT_EQ(b.window_count, *store().CountWindows("pioneer3dx", b.id)) << when << ", " << b.name;
    }
  };
  for (std::int64_t s = 0; s < 4; ++s) {
    TelemetryWindow window = TestWindow("pioneer3dx", "gw-1", s);
    window.behaviour_id = s % 2 == 0 ? pr1->id : pu1->id;
    ASSERT_TRUE(store().InsertWindow(window).ok());
  }
  ASSERT_TRUE(store().InsertWindow(TestWindow("pioneer3dx", "gw-1", 4)).ok());  // no behaviour
  EXPECT_EQ(store().GetPlatform("pioneer3dx")->window_count, 5);
  EXPECT_EQ(store().GetBehaviour(pr1->id)->window_count, 2);
  expect_counts_match("after inserts");

  TelemetryWindow retry = TestWindow("pioneer3dx", "gw-1", 0);
  retry.behaviour_id = pr1->id;
  ASSERT_FALSE(store().InsertWindow(retry)->newly_stored);
  TelemetryWindow unknown_behaviour = TestWindow("pioneer3dx", "gw-1", 6);
  unknown_behaviour.behaviour_id = 999;
  TelemetryWindow good = TestWindow("pioneer3dx", "gw-1", 5);
  good.behaviour_id = pr1->id;
  ASSERT_FALSE(store().InsertWindows({good, unknown_behaviour}).ok());  // the batch stores nothing
  EXPECT_EQ(store().GetPlatform("pioneer3dx")->window_count, 5);
  expect_counts_match("after a retry and a refused batch");

  Database raw = RawConnection();
  ASSERT_TRUE(raw.Exec("DELETE FROM telemetry_windows WHERE sequence IN (0, 4)").ok());
  EXPECT_EQ(store().GetPlatform("pioneer3dx")->window_count, 3);
  EXPECT_EQ(store().GetBehaviour(pr1->id)->window_count, 1);
  expect_counts_match("after deletions");
  EXPECT_EQ(store().GetPlatform("spherobolt")->window_count, 0);
}

// What a library is built from: the behaviours of the labels asked that have windows on the
// platform, by id whatever their label, and nothing of other platforms.
TEST_F(TelemetryTest, BehavioursWithWindowsAreThoseOfTheLabelsAskedThatHaveTelemetryById) {
  std::vector<BehaviourRecord> added;
  for (const auto& [name, label] : {std::pair{"PC1", "collective"}, std::pair{"PR1", "random"},
                                    std::pair{"PU1", "unlabelled"}, std::pair{"PR2", "random"},
                                    std::pair{"PC2", "collective"}}) {
    Result<BehaviourRecord> b = store().AddBehaviour({0, "pioneer3dx", name, "preset", label, TestParams(), 0});
    ASSERT_TRUE(b.ok()) << b.status().message();
    added.push_back(*b);
  }
  Result<BehaviourRecord> other = store().AddBehaviour({0, "spherobolt", "SR1", "preset", "random", TestParams(), 0});
  ASSERT_TRUE(other.ok());
  std::int64_t sequence = 0;
  for (std::int64_t id : {added[0].id, added[1].id, added[2].id, added[4].id, added[4].id}) {  // PR2 has none
    TelemetryWindow window = TestWindow("pioneer3dx", "gw-1", ++sequence);
    window.behaviour_id = id;
    ASSERT_TRUE(store().InsertWindow(window).ok());
  }
  TelemetryWindow elsewhere = TestWindow("spherobolt", "gw-2", 1);
  elsewhere.behaviour_id = other->id;
  ASSERT_TRUE(store().InsertWindow(elsewhere).ok());

  const auto names = [&](std::vector<std::string_view> labels) {
    Result<std::vector<BehaviourRecord>> found = store().ListBehavioursWithWindows("pioneer3dx", labels);
    EXPECT_TRUE(found.ok()) << found.status().message();
    std::vector<std::string> out;
    for (const BehaviourRecord& b : found.ok() ? *found : std::vector<BehaviourRecord>{}) out.push_back(b.name);
    return out;
  };
  EXPECT_THAT(names({"random", "collective"}), ElementsAre("PC1", "PR1", "PC2"));
  EXPECT_THAT(names({"random"}), ElementsAre("PR1"));
  EXPECT_THAT(names({"unlabelled"}), ElementsAre("PU1"));
  const std::vector<std::string_view> collective = {"collective"};
  Result<std::vector<BehaviourRecord>> found = store().ListBehavioursWithWindows("pioneer3dx", collective);
  ASSERT_TRUE(found.ok());
  ASSERT_EQ(found->size(), 2u);
  EXPECT_EQ((*found)[1].id, added[4].id);
  EXPECT_EQ((*found)[1].window_count, 2);

  const std::vector<std::string_view> none, unknown = {"swarm"};
  EXPECT_EQ(store().ListBehavioursWithWindows("pioneer3dx", none).status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(store().ListBehavioursWithWindows("pioneer3dx", unknown).status().message(),
              AllOf(HasSubstr("label"), HasSubstr("swarm"), HasSubstr("must be one of random, collective")));
  EXPECT_EQ(store().ListBehavioursWithWindows("roomba", collective).status().code(), Status::Code::kNotFound);
}

TEST_F(TelemetryTest, PlatformsCountTheirBehavioursByLabel) {
  ASSERT_TRUE(store().AddBehaviour({0, "pioneer3dx", "PR1", "preset", "random", TestParams(), 0}).ok());
  ASSERT_TRUE(store().AddBehaviour({0, "pioneer3dx", "PR2", "sampled", "random", TestParams(0.2), 0}).ok());
  ASSERT_TRUE(store().AddBehaviour({0, "pioneer3dx", "PC1", "tuned", "collective", TestParams(0.3), 0}).ok());
  ASSERT_TRUE(store().AddBehaviour({0, "spherobolt", "SU1", "telemetry", "unlabelled", TestParams(), 0}).ok());
  Result<std::vector<PlatformRecord>> platforms = store().ListPlatforms();
  ASSERT_TRUE(platforms.ok());
  ASSERT_EQ(platforms->size(), 2u);
  EXPECT_EQ((*platforms)[0].behaviours.random, 2);
  EXPECT_EQ((*platforms)[0].behaviours.collective, 1);
  EXPECT_EQ((*platforms)[0].behaviours.unlabelled, 0);
  EXPECT_EQ((*platforms)[1].behaviours.unlabelled, 1);
  EXPECT_EQ((*platforms)[1].behaviours.random, 0);
}

TEST_F(TelemetryTest, StoredWindowsCannotBeRewrittenEvenThroughRawSql) {
  ASSERT_TRUE(store().InsertWindow(TestWindow("pioneer3dx", "gw-1", 0)).ok());
  Database raw = RawConnection();
  const Status moved = raw.Exec("UPDATE telemetry_windows SET platform = 'spherobolt'");
  EXPECT_EQ(moved.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(moved.message(), HasSubstr("telemetry windows are immutable"));
  EXPECT_EQ(Count("pioneer3dx"), 1);
  EXPECT_EQ(store().GetPlatform("spherobolt")->window_count, 0);
}

TEST_F(TelemetryTest, LastSequenceIsTheHighestStoredPerGateway) {
  EXPECT_FALSE(store().LastSequence("gw-1")->has_value());
  for (std::int64_t s : {5, 3, 9, 7}) ASSERT_TRUE(store().InsertWindow(TestWindow("pioneer3dx", "gw-1", s)).ok());
  ASSERT_TRUE(store().InsertWindow(TestWindow("spherobolt", "gw-2", 2)).ok());
  EXPECT_EQ(*store().LastSequence("gw-1"), 9);
  EXPECT_EQ(*store().LastSequence("gw-2"), 2);
  EXPECT_EQ(store().LastSequence("").status().code(), Status::Code::kInvalidArgument);
}

TEST_F(TelemetryTest, ConcurrentInsertsFromFourThreadsAllLand) {
  constexpr int kThreads = 4;
  constexpr int kWindowsPerThread = 25;
  std::vector<std::thread> threads;
  std::atomic<int> failures{0};
  std::atomic<int> retries_reported_new{0};
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      const std::string gateway = "gw-" + std::to_string(t);
      for (int s = 0; s < kWindowsPerThread; ++s) {
        const TelemetryWindow window = TestWindow("pioneer3dx", gateway, s, 3, 4, static_cast<float>(t));
        if (!store().InsertWindow(window).ok()) ++failures;
        // Every other window is retried at once, as after a lost acknowledgement; reads interleave.
        if (s % 2 == 0) {
          Result<WindowAck> retry = store().InsertWindow(window);
          if (!retry.ok()) ++failures;
          if (retry.ok() && retry->newly_stored) ++retries_reported_new;
        }
        if (!store().LastSequence(gateway).ok()) ++failures;
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  EXPECT_EQ(failures.load(), 0);
  EXPECT_EQ(retries_reported_new.load(), 0);
  EXPECT_EQ(Count(), kThreads * kWindowsPerThread);
  for (int t = 0; t < kThreads; ++t) {
    EXPECT_EQ(*store().LastSequence("gw-" + std::to_string(t)), kWindowsPerThread - 1);
  }
}

}  // namespace
}  // namespace comot
