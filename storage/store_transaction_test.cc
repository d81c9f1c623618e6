// Store::Transact: what a body does is committed together or not at all, whether the body itself
// fails or one of its writes does; and the behaviour lookup by parameters it offers.
#include "storage/store_transaction.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "storage/store_test_support.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

class StoreTransactionTest : public StoreTest {
 protected:
  void SetUp() override {
    StoreTest::SetUp();
    CreatePlatform("spherobolt");
    Result<JobRecord> job = store().CreateJob({"job-1", "grow", "spherobolt", "{}"});
    ASSERT_TRUE(job.ok()) << job.status().message();
  }

  // One growth step as the server stores it: behaviour, its window, a version, a growth row, the job.
  Status GrowthStep(StoreTransaction& t, int iteration, int library_version_offset = 0) {
    Result<BehaviourRecord> behaviour = t.AddBehaviour(
        {0, "spherobolt", "tuned-" + std::to_string(iteration), "tuned", "collective", TestParams(iteration), 0});
    if (!behaviour.ok()) return behaviour.status();
    TelemetryWindow window = TestWindow("spherobolt", "job-1", iteration);
    window.behaviour_id = behaviour->id;
    if (Result<WindowAck> ack = t.InsertWindow(window); !ack.ok()) return ack.status();
    LibraryVersionRecord version = TestVersion("spherobolt");
    version.origin = "grow";
    version.job_id = "job-1";
    Result<int> number = t.AddLibraryVersionAndActivate(version);
    if (!number.ok()) return number.status();
    Result<GrowthRecord> growth =
        t.AppendGrowth({0, "spherobolt", iteration, *number + library_version_offset, 6, iteration, "{}", 0});
    if (!growth.ok()) return growth.status();
    JobUpdate progress;
    progress.state = "running";
    progress.progress = iteration / 6.0;
    return t.UpdateJob("job-1", progress).status();
  }

  void ExpectRows(size_t behaviours, std::int64_t windows, size_t versions, size_t growth) {
    EXPECT_EQ(store().ListBehaviours("spherobolt")->size(), behaviours);
    EXPECT_EQ(*store().CountWindows("spherobolt"), windows);
    EXPECT_EQ(store().ListLibraryVersions("spherobolt")->size(), versions);
    EXPECT_EQ(store().ListGrowth("spherobolt")->size(), growth);
  }
};

TEST_F(StoreTransactionTest, ABodyThatSucceedsCommitsEverything) {
  ASSERT_TRUE(store().Transact([&](StoreTransaction& t) { return GrowthStep(t, 1); }).ok());
  ExpectRows(1, 1, 1, 1);
  EXPECT_EQ(**store().ActiveVersion("spherobolt"), 1);
  EXPECT_DOUBLE_EQ(store().GetJob("job-1")->progress, 1 / 6.0);
}

TEST_F(StoreTransactionTest, AFailingWriteMidwayLeavesNothing) {
  ASSERT_TRUE(store().Transact([&](StoreTransaction& t) { return GrowthStep(t, 1); }).ok());
  // The growth row names a version that does not exist: everything before it must go too.
  const Status failed = store().Transact([&](StoreTransaction& t) { return GrowthStep(t, 2, 40); });
  EXPECT_EQ(failed.code(), Status::Code::kNotFound);
  EXPECT_THAT(failed.message(), HasSubstr("library_version"));
  ExpectRows(1, 1, 1, 1);
  EXPECT_EQ(**store().ActiveVersion("spherobolt"), 1);
  EXPECT_DOUBLE_EQ(store().GetJob("job-1")->progress, 1 / 6.0);
}

TEST_F(StoreTransactionTest, ABodyThatFailsLeavesNothing) {
  const Status cancelled = store().Transact([&](StoreTransaction& t) -> Status {
    COMOT_RETURN_IF_ERROR(GrowthStep(t, 1));
    return Status::Cancelled("stop");
  });
  EXPECT_EQ(cancelled.code(), Status::Code::kCancelled);
  ExpectRows(0, 0, 0, 0);
  EXPECT_FALSE(store().ActiveVersion("spherobolt")->has_value());
  EXPECT_EQ(store().GetJob("job-1")->state, "queued");
}

TEST_F(StoreTransactionTest, AFinishedJobRefusesTheStepThatWouldReportOnIt) {
  JobUpdate cancel;
  cancel.state = "cancelled";
  ASSERT_TRUE(store().UpdateJob("job-1", cancel).ok());
  const Status refused = store().Transact([&](StoreTransaction& t) { return GrowthStep(t, 1); });
  EXPECT_EQ(refused.code(), Status::Code::kFailedPrecondition);
  ExpectRows(0, 0, 0, 0);
}

TEST_F(StoreTransactionTest, BehavioursAreFoundByExactParameters) {
  Result<BehaviourRecord> added =
      store().AddBehaviour({0, "spherobolt", "SR1", "preset", "random", TestParams(0.5), 0});
  ASSERT_TRUE(added.ok());
  ASSERT_TRUE(store()
                  .Transact([&](StoreTransaction& t) -> Status {
                    Result<std::optional<BehaviourRecord>> found =
                        t.FindBehaviourByParams("spherobolt", TestParams(0.5));
                    EXPECT_TRUE(found.ok());
                    EXPECT_TRUE(found->has_value());
                    EXPECT_EQ((*found)->id, added->id);
                    SwarmParams other = TestParams(0.5);
                    other[Param::kPa] += 1e-12;
                    EXPECT_FALSE(t.FindBehaviourByParams("spherobolt", other)->has_value());
                    EXPECT_EQ(t.FindBehaviourByParams("roomba", other).status().code(), Status::Code::kNotFound);
                    return Status::Ok();
                  })
                  .ok());
}

}  // namespace
}  // namespace comot
