// Library versions (immutability, numbering), the active pointer (rollback, transactional
// add-and-activate) and append-only growth history.
#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "storage/database.h"
#include "storage/store.h"
#include "storage/store_test_support.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

class LibraryTest : public StoreTest {
 protected:
  void SetUp() override {
    StoreTest::SetUp();
    CreatePlatform("pioneer3dx");
    CreatePlatform("spherobolt");
  }

  std::vector<int> VersionNumbers(const std::string& platform) {
    std::vector<int> numbers;
    Result<std::vector<LibraryVersionRecord>> versions = store().ListLibraryVersions(platform);
    EXPECT_TRUE(versions.ok()) << versions.status().message();
    if (versions.ok()) {
      for (const LibraryVersionRecord& version : *versions) numbers.push_back(version.version);
    }
    return numbers;
  }
};

TEST_F(LibraryTest, VersionsAreNumberedPerPlatform) {
  for (int expected = 1; expected <= 3; ++expected) {
    now_ms_ += 10;
    Result<int> added = store().AddLibraryVersion(TestVersion("pioneer3dx", "v" + std::to_string(expected)));
    ASSERT_TRUE(added.ok()) << added.status().message();
    EXPECT_EQ(*added, expected);
  }
  Result<int> sphero = store().AddLibraryVersion(TestVersion("spherobolt"));
  ASSERT_TRUE(sphero.ok());
  EXPECT_EQ(*sphero, 1);
  EXPECT_EQ(VersionNumbers("pioneer3dx"), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(VersionNumbers("spherobolt"), (std::vector<int>{1}));

  Result<LibraryVersionRecord> second = store().GetLibraryVersion("pioneer3dx", 2);
  ASSERT_TRUE(second.ok());
  const LibraryVersionRecord expected = TestVersion("pioneer3dx", "v2");
  EXPECT_EQ(second->note, "v2");
  EXPECT_EQ(second->library_json, expected.library_json);
  EXPECT_EQ(second->mode, "robust");
  EXPECT_EQ(second->view, "recognition");
  EXPECT_EQ(second->selection, "same_name");
  EXPECT_EQ(second->source_statistics_id, "boids-balanced-1");
  EXPECT_EQ(second->random_count, 6);
  EXPECT_EQ(second->collective_count, 2);
  EXPECT_EQ(second->balance, "robot_share");
  EXPECT_EQ(second->source_structured_share, 0.25);
  EXPECT_EQ(second->window_count, 17);
  EXPECT_EQ(second->build_seconds, 0.125);
  EXPECT_EQ(second->robot_rows, 4320);
  EXPECT_EQ(second->mean_parameter_kld, 0.5);
  EXPECT_EQ(second->mean_feature_kld, 0.75);
  EXPECT_EQ(second->origin, "rebuild");
  EXPECT_FALSE(second->job_id.has_value());
  EXPECT_EQ(second->created_at_ms, 1'700'000'000'020);

  Result<LibraryVersionRecord> missing = store().GetLibraryVersion("pioneer3dx", 4);
  EXPECT_EQ(missing.status().code(), Status::Code::kNotFound);
  EXPECT_THAT(missing.status().message(), HasSubstr("platform 'pioneer3dx' has no library version 4"));
  EXPECT_EQ(store().AddLibraryVersion(TestVersion("roomba")).status().code(), Status::Code::kNotFound);
}

TEST_F(LibraryTest, InvalidVersionsAreRejectedNamingTheField) {
  LibraryVersionRecord bad = TestVersion("pioneer3dx");
  bad.origin = "copied";
  EXPECT_THAT(store().AddLibraryVersion(bad).status().message(),
              HasSubstr("origin 'copied' must be one of rebuild, grow, import"));
  bad = TestVersion("pioneer3dx");
  bad.source_structured_share = 1.5;
  EXPECT_THAT(store().AddLibraryVersion(bad).status().message(), HasSubstr("source_structured_share"));
  bad = TestVersion("pioneer3dx");
  bad.mean_feature_kld = std::nan("");
  EXPECT_THAT(store().AddLibraryVersion(bad).status().message(), HasSubstr("mean_feature_kld must be finite"));
  bad = TestVersion("pioneer3dx");
  bad.window_count = -1;
  EXPECT_THAT(store().AddLibraryVersion(bad).status().message(), HasSubstr("window_count must not be negative"));
  bad = TestVersion("pioneer3dx");
  bad.library_json = "{\"r2b\": ";
  Result<int> not_json = store().AddLibraryVersion(bad);
  EXPECT_EQ(not_json.status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(not_json.status().message(), HasSubstr("library_json must be valid JSON"));
  bad = TestVersion("pioneer3dx");
  bad.collective_count = -1;
  EXPECT_THAT(store().AddLibraryVersion(bad).status().message(), HasSubstr("collective_count"));
  bad = TestVersion("pioneer3dx");
  bad.mode = "";
  EXPECT_THAT(store().AddLibraryVersion(bad).status().message(), HasSubstr("mode must not be empty"));
  bad = TestVersion("pioneer3dx");
  bad.job_id = "0123456789abcdef";
  EXPECT_EQ(store().AddLibraryVersion(bad).status().code(), Status::Code::kNotFound);
  EXPECT_TRUE(VersionNumbers("pioneer3dx").empty());
}

TEST_F(LibraryTest, VersionsCannotBeChangedOrDeletedEvenThroughRawSql) {
  ASSERT_TRUE(store().AddLibraryVersion(TestVersion("pioneer3dx", "original")).ok());
  Database raw = RawConnection();
  const Status update = raw.Exec("UPDATE library_versions SET note = 'rewritten' WHERE version = 1");
  EXPECT_EQ(update.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(update.message(), HasSubstr("library versions are immutable"));
  const Status remove = raw.Exec("DELETE FROM library_versions");
  EXPECT_EQ(remove.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(remove.message(), HasSubstr("cannot be deleted"));

  Result<LibraryVersionRecord> stored = store().GetLibraryVersion("pioneer3dx", 1);
  ASSERT_TRUE(stored.ok());
  EXPECT_EQ(stored->note, "original");
}

TEST_F(LibraryTest, SetActiveVersionRollsBack) {
  Result<std::optional<int>> none = store().ActiveVersion("pioneer3dx");
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(none->has_value());
  ASSERT_TRUE(store().AddLibraryVersionAndActivate(TestVersion("pioneer3dx")).ok());
  ASSERT_TRUE(store().AddLibraryVersionAndActivate(TestVersion("pioneer3dx")).ok());
  EXPECT_EQ(*store().ActiveVersion("pioneer3dx"), 2);

  ASSERT_TRUE(store().SetActiveVersion("pioneer3dx", 1).ok());
  EXPECT_EQ(*store().ActiveVersion("pioneer3dx"), 1);
  EXPECT_EQ(VersionNumbers("pioneer3dx"), (std::vector<int>{1, 2}));  // rolling back keeps the newer version

  const Status unknown = store().SetActiveVersion("pioneer3dx", 3);
  EXPECT_EQ(unknown.code(), Status::Code::kNotFound);
  EXPECT_THAT(unknown.message(), HasSubstr("has no library version 3"));
  EXPECT_EQ(*store().ActiveVersion("pioneer3dx"), 1);
  // Another platform's version numbers are not this platform's.
  EXPECT_EQ(store().SetActiveVersion("spherobolt", 1).code(), Status::Code::kNotFound);
  EXPECT_FALSE(store().ActiveVersion("spherobolt")->has_value());
  EXPECT_EQ(store().SetActiveVersion("roomba", 1).code(), Status::Code::kNotFound);
  EXPECT_EQ(store().ActiveVersion("roomba").status().code(), Status::Code::kNotFound);

  Reopen();
  EXPECT_EQ(*store().ActiveVersion("pioneer3dx"), 1);
}

TEST_F(LibraryTest, AddAndActivateFailingMidwayChangesNothing) {
  ASSERT_TRUE(store().AddLibraryVersionAndActivate(TestVersion("pioneer3dx", "good")).ok());

  // Make the second half (moving the active pointer) fail after the version row was inserted.
  Database raw = RawConnection();
  ASSERT_TRUE(raw.Exec("CREATE TRIGGER simulated_failure BEFORE UPDATE ON active_versions "
                       "BEGIN SELECT RAISE(ABORT, 'simulated failure while activating'); END")
                  .ok());
  Result<int> failed = store().AddLibraryVersionAndActivate(TestVersion("pioneer3dx", "doomed"));
  ASSERT_FALSE(failed.ok());
  EXPECT_THAT(failed.status().message(), HasSubstr("simulated failure while activating"));
  EXPECT_EQ(VersionNumbers("pioneer3dx"), (std::vector<int>{1}));
  EXPECT_EQ(*store().ActiveVersion("pioneer3dx"), 1);

  // Activating on an unknown platform fails before anything is written, anywhere.
  EXPECT_EQ(store().AddLibraryVersionAndActivate(TestVersion("roomba")).status().code(), Status::Code::kNotFound);
  EXPECT_EQ(VersionNumbers("pioneer3dx"), (std::vector<int>{1}));

  ASSERT_TRUE(raw.Exec("DROP TRIGGER simulated_failure").ok());
  Result<int> retried = store().AddLibraryVersionAndActivate(TestVersion("pioneer3dx", "retried"));
  ASSERT_TRUE(retried.ok()) << retried.status().message();
  EXPECT_EQ(*retried, 2);  // the failed attempt did not use up a number
  EXPECT_EQ(*store().ActiveVersion("pioneer3dx"), 2);
  EXPECT_EQ(store().GetLibraryVersion("pioneer3dx", 2)->note, "retried");
}

TEST_F(LibraryTest, GrowthHistoryIsAppendOnly) {
  ASSERT_TRUE(store().AddLibraryVersion(TestVersion("pioneer3dx")).ok());
  ASSERT_TRUE(store().AddLibraryVersion(TestVersion("pioneer3dx")).ok());
  Result<GrowthRecord> first = store().AppendGrowth({0, "pioneer3dx", 1, 1, 6, 1, R"({"accuracy": 0.8})", 0});
  ASSERT_TRUE(first.ok()) << first.status().message();
  Result<GrowthRecord> second = store().AppendGrowth({0, "pioneer3dx", 2, 2, 6, 2, R"({"accuracy": 0.9})", 0});
  ASSERT_TRUE(second.ok());
  EXPECT_LT(first->id, second->id);

  Database raw = RawConnection();
  const Status update = raw.Exec("UPDATE growth_history SET collective_count = 6");
  EXPECT_EQ(update.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(update.message(), HasSubstr("growth history is append-only"));
  EXPECT_EQ(raw.Exec("DELETE FROM growth_history WHERE iteration = 1").code(), Status::Code::kFailedPrecondition);

  Result<std::vector<GrowthRecord>> history = store().ListGrowth("pioneer3dx");
  ASSERT_TRUE(history.ok());
  ASSERT_EQ(history->size(), 2u);
  EXPECT_EQ((*history)[0].iteration, 1);
  EXPECT_EQ((*history)[0].collective_count, 1);
  EXPECT_EQ((*history)[0].metrics_json, R"({"accuracy": 0.8})");
  EXPECT_EQ((*history)[1].iteration, 2);
  EXPECT_EQ((*history)[1].library_version, 2);

  Result<GrowthRecord> unknown_version = store().AppendGrowth({0, "pioneer3dx", 3, 9, 6, 3, "{}", 0});
  EXPECT_EQ(unknown_version.status().code(), Status::Code::kNotFound);
  EXPECT_THAT(unknown_version.status().message(), HasSubstr("library_version"));
  EXPECT_EQ(store().AppendGrowth({0, "spherobolt", 1, 1, 6, 3, "{}", 0}).status().code(), Status::Code::kNotFound);
  EXPECT_THAT(store().AppendGrowth({0, "pioneer3dx", 3, 2, 6, 3, "not json", 0}).status().message(),
              HasSubstr("metrics_json must be valid JSON"));
  EXPECT_THAT(store().AppendGrowth({0, "pioneer3dx", -1, 2, 6, 3, "{}", 0}).status().message(),
              HasSubstr("iteration"));
  EXPECT_EQ(store().ListGrowth("pioneer3dx")->size(), 2u);
}

// How each step's tuned behaviour was judged is kept beside it: the verdict's label, the ground
// truth's share (none for an unverified step), the library's own fraction and exploration.
TEST_F(LibraryTest, GrowthStepsKeepTheirVerdicts) {
  ASSERT_TRUE(store().AddLibraryVersion(TestVersion("pioneer3dx")).ok());
  GrowthRecord rejected{0, "pioneer3dx", 1, 1, 7, 0, "{}", 0};
  rejected.label = "random";
  rejected.ground_truth_share = 0.25;
  rejected.library_structured_fraction = 0.75;
  rejected.explored = true;
  ASSERT_TRUE(store().AppendGrowth(rejected).ok());
  ASSERT_TRUE(store().AppendGrowth({0, "pioneer3dx", 2, 1, 7, 1, "{}", 0}).ok());  // unverified, as before

  const std::vector<GrowthRecord> history = *store().ListGrowth("pioneer3dx");
  ASSERT_EQ(history.size(), 2u);
  EXPECT_EQ(history[0].label, "random");
  EXPECT_EQ(history[0].ground_truth_share, 0.25);
  EXPECT_EQ(history[0].library_structured_fraction, 0.75);
  EXPECT_TRUE(history[0].explored);
  EXPECT_EQ(history[1].label, "collective");
  EXPECT_FALSE(history[1].ground_truth_share.has_value());
  EXPECT_FALSE(history[1].explored);

  GrowthRecord bad = rejected;
  bad.label = "unlabelled";
  EXPECT_THAT(store().AppendGrowth(bad).status().message(), HasSubstr("must be one of random, collective"));
  bad = rejected;
  bad.ground_truth_share = 1.5;
  EXPECT_THAT(store().AppendGrowth(bad).status().message(), HasSubstr("ground_truth_share must be within [0, 1]"));
  bad = rejected;
  bad.library_structured_fraction = std::nan("");
  EXPECT_THAT(store().AppendGrowth(bad).status().message(),
              HasSubstr("library_structured_fraction must be within [0, 1]"));
  EXPECT_EQ(store().ListGrowth("pioneer3dx")->size(), 2u);
}

}  // namespace
}  // namespace comot
