// Job lifecycle, final states, and recovery of jobs a crashed server left behind.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "storage/store.h"
#include "storage/store_test_support.h"

namespace comot {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;

class JobsTest : public StoreTest {
 protected:
  void SetUp() override {
    StoreTest::SetUp();
    CreatePlatform("pioneer3dx");
  }

  JobRecord Create(const std::string& id = "", const std::string& kind = "grow") {
    Result<JobRecord> job = store().CreateJob({id, kind, "pioneer3dx", R"({"iterations": 5})"});
    EXPECT_TRUE(job.ok()) << job.status().message();
    return job.ok() ? *job : JobRecord{};
  }
};

TEST_F(JobsTest, AJobGoesFromQueuedThroughRunningToSucceeded) {
  const JobRecord created = Create();
  EXPECT_THAT(created.id, MatchesRegex("[0-9a-f]{16}"));
  EXPECT_EQ(created.state, "queued");
  EXPECT_EQ(created.progress, 0.0);
  EXPECT_EQ(created.result_json, "null");
  EXPECT_EQ(created.spec_json, R"({"iterations": 5})");
  EXPECT_EQ(created.created_at_ms, created.updated_at_ms);

  now_ms_ += 250;
  Result<JobRecord> running = store().UpdateJob(created.id, {"running", 0.4, "iteration 2 of 5", std::nullopt});
  ASSERT_TRUE(running.ok()) << running.status().message();
  EXPECT_EQ(running->state, "running");
  EXPECT_EQ(running->progress, 0.4);
  EXPECT_EQ(running->result_json, "null");
  EXPECT_EQ(running->updated_at_ms, created.created_at_ms + 250);

  // Only the given fields change.
  ASSERT_TRUE(store().UpdateJob(created.id, {std::nullopt, 0.6, std::nullopt, std::nullopt}).ok());
  Result<JobRecord> progressed = store().GetJob(created.id);
  ASSERT_TRUE(progressed.ok());
  EXPECT_EQ(progressed->state, "running");
  EXPECT_EQ(progressed->progress, 0.6);
  EXPECT_EQ(progressed->message, "iteration 2 of 5");

  now_ms_ += 250;
  ASSERT_TRUE(store().UpdateJob(created.id, {"succeeded", 1.0, "done", R"({"version": 3})"}).ok());
  Result<JobRecord> done = store().GetJob(created.id);
  ASSERT_TRUE(done.ok());
  EXPECT_EQ(done->state, "succeeded");
  EXPECT_EQ(done->result_json, R"({"version": 3})");
  EXPECT_EQ(done->created_at_ms, created.created_at_ms);
  EXPECT_EQ(done->updated_at_ms, created.created_at_ms + 500);

  const Result<JobRecord> after = store().UpdateJob(created.id, {"running", std::nullopt, std::nullopt, std::nullopt});
  EXPECT_EQ(after.status().code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(after.status().message(), HasSubstr("has already succeeded"));
}

TEST_F(JobsTest, ACancelledJobTellsItsWorkerToStop) {
  const JobRecord job = Create();
  ASSERT_TRUE(store().UpdateJob(job.id, {"running", 0.1, std::nullopt, std::nullopt}).ok());
  ASSERT_TRUE(store().UpdateJob(job.id, {"cancelled", std::nullopt, "cancelled by user", std::nullopt}).ok());
  const Result<JobRecord> progress = store().UpdateJob(job.id, {std::nullopt, 0.2, std::nullopt, std::nullopt});
  EXPECT_EQ(progress.status().code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(progress.status().message(), HasSubstr("has already been cancelled"));
  EXPECT_EQ(store().GetJob(job.id)->progress, 0.1);
}

TEST_F(JobsTest, CallerChosenIdsMustBeUnique) {
  const JobRecord job = Create("rebuild-0001", "rebuild");
  EXPECT_EQ(job.id, "rebuild-0001");
  EXPECT_EQ(job.kind, "rebuild");
  Result<JobRecord> again = store().CreateJob({"rebuild-0001", "rebuild", "pioneer3dx", "{}"});
  EXPECT_EQ(again.status().code(), Status::Code::kAlreadyExists);
  EXPECT_THAT(again.status().message(), HasSubstr("job 'rebuild-0001' already exists"));
  EXPECT_NE(Create().id, Create().id);  // generated ids differ
}

TEST_F(JobsTest, InvalidJobsAndUpdatesAreRejectedNamingTheField) {
  EXPECT_THAT(store().CreateJob({"", "train", "pioneer3dx", "{}"}).status().message(),
              HasSubstr("kind 'train' must be one of grow, rebuild"));
  EXPECT_EQ(store().CreateJob({"", "grow", "roomba", "{}"}).status().code(), Status::Code::kNotFound);
  EXPECT_THAT(store().CreateJob({"has space", "grow", "pioneer3dx", "{}"}).status().message(), HasSubstr("job id"));
  EXPECT_THAT(store().CreateJob({"", "grow", "pioneer3dx", "{"}).status().message(),
              HasSubstr("spec_json must be valid JSON"));

  const JobRecord job = Create();
  EXPECT_THAT(store().UpdateJob(job.id, {"paused", std::nullopt, std::nullopt, std::nullopt}).status().message(),
              HasSubstr("state 'paused' must be one of queued, running, succeeded, failed, cancelled"));
  EXPECT_THAT(store().UpdateJob(job.id, {std::nullopt, 1.5, std::nullopt, std::nullopt}).status().message(),
              HasSubstr("progress must be within [0, 1]"));
  EXPECT_EQ(store().UpdateJob(job.id, {std::nullopt, std::nan(""), std::nullopt, std::nullopt}).status().code(),
            Status::Code::kInvalidArgument);
  EXPECT_THAT(store().UpdateJob(job.id, {"succeeded", std::nullopt, std::nullopt, "{oops"}).status().message(),
              HasSubstr("result_json must be valid JSON"));
  EXPECT_EQ(store().GetJob(job.id)->state, "queued");  // none of the rejected updates applied
  EXPECT_EQ(store().GetJob("nope").status().code(), Status::Code::kNotFound);
  EXPECT_EQ(store().UpdateJob("nope", {}).status().code(), Status::Code::kNotFound);
  EXPECT_EQ(store().ListJobs("sleeping").status().code(), Status::Code::kInvalidArgument);
}

TEST_F(JobsTest, JobsAreListedOldestFirstAndByState) {
  const JobRecord a = Create("a");
  now_ms_ += 1;
  const JobRecord b = Create("b");
  now_ms_ += 1;
  const JobRecord c = Create("c");
  ASSERT_TRUE(store().UpdateJob(b.id, {"running", std::nullopt, std::nullopt, std::nullopt}).ok());

  Result<std::vector<JobRecord>> all = store().ListJobs();
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 3u);
  EXPECT_EQ((*all)[0].id, "a");
  EXPECT_EQ((*all)[1].id, "b");
  EXPECT_EQ((*all)[2].id, "c");
  Result<std::vector<JobRecord>> queued = store().ListJobs("queued");
  ASSERT_TRUE(queued.ok());
  ASSERT_EQ(queued->size(), 2u);
  EXPECT_EQ((*queued)[0].id, "a");
  EXPECT_EQ((*queued)[1].id, "c");
  EXPECT_EQ(store().ListJobs("running")->size(), 1u);
  EXPECT_TRUE(store().ListJobs("failed")->empty());
}

TEST_F(JobsTest, ReopeningMarksJobsAPreviousProcessLeftUnfinishedInterrupted) {
  const JobRecord queued = Create("queued-job");
  const JobRecord running = Create("running-job");
  const JobRecord succeeded = Create("succeeded-job");
  const JobRecord cancelled = Create("cancelled-job");
  ASSERT_TRUE(store().UpdateJob(running.id, {"running", 0.5, "iteration 3", std::nullopt}).ok());
  ASSERT_TRUE(store().UpdateJob(succeeded.id, {"succeeded", 1.0, "done", "{}"}).ok());
  ASSERT_TRUE(store().UpdateJob(cancelled.id, {"cancelled", std::nullopt, "by user", std::nullopt}).ok());

  now_ms_ += 60'000;  // the server comes back a minute later
  Reopen();

  for (const std::string& id : {queued.id, running.id}) {
    Result<JobRecord> job = store().GetJob(id);
    ASSERT_TRUE(job.ok());
    EXPECT_EQ(job->state, "interrupted") << id;
    EXPECT_EQ(job->message, "interrupted by server restart") << id;
    EXPECT_EQ(job->updated_at_ms, now_ms_.load()) << id;
  }
  EXPECT_EQ(store().GetJob(running.id)->progress, 0.5);  // how far it got is kept
  EXPECT_EQ(store().GetJob(succeeded.id)->state, "succeeded");
  EXPECT_EQ(store().GetJob(succeeded.id)->message, "done");
  EXPECT_EQ(store().GetJob(cancelled.id)->state, "cancelled");
  EXPECT_EQ(store().ListJobs("interrupted")->size(), 2u);

  Result<int> again = store().RecoverInterruptedJobs();
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, 0);
  const JobRecord fresh = Create();
  Result<int> recovered = store().RecoverInterruptedJobs();
  ASSERT_TRUE(recovered.ok());
  EXPECT_EQ(*recovered, 1);
  EXPECT_EQ(store().GetJob(fresh.id)->state, "interrupted");
}

}  // namespace
}  // namespace comot
