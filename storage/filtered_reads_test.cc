// SQLite's plans for the store's filtered reads, on a file with the store's schema: every case is
// searched on its index, and one behaviour's windows come in stored order without a sort, so a read
// costs what it returns, not what the platform has stored (issue 16).
#include "storage/filtered_reads.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "storage/store_test_support.h"

namespace comot {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

class FilteredReadsTest : public StoreTest {
 protected:
  // EXPLAIN QUERY PLAN's steps, one line each.
  std::string Plan(const std::string& sql) {
    Database raw = RawConnection();
    Result<Statement> explain = raw.Prepare("EXPLAIN QUERY PLAN " + sql);
    EXPECT_TRUE(explain.ok()) << explain.status().message();
    if (!explain.ok()) return "";
    std::string plan;
    for (;;) {
      Result<bool> row = explain->Step();
      EXPECT_TRUE(row.ok()) << row.status().message();
      if (!row.ok() || !*row) return plan;
      plan += explain->ColumnText(3) + "\n";
    }
  }
};

TEST_F(FilteredReadsTest, OneBehavioursWindowsAreSearchedOnPlatformAndBehaviourInStoredOrder) {
  EXPECT_THAT(Plan(SelectWindowsSql("*", WindowScope::kOneBehaviour)),
              AllOf(HasSubstr("SEARCH telemetry_windows USING INDEX telemetry_windows_by_platform "
                              "(platform=? AND behaviour_id=?)"),
                    Not(HasSubstr("SCAN")), Not(HasSubstr("TEMP B-TREE"))));
  EXPECT_THAT(Plan(CountWindowsSql(WindowScope::kOneBehaviour)),
              AllOf(HasSubstr("SEARCH telemetry_windows USING COVERING INDEX telemetry_windows_by_platform "
                              "(platform=? AND behaviour_id=?)"),
                    Not(HasSubstr("SCAN"))));
}

TEST_F(FilteredReadsTest, APlatformsWindowsAreSearchedOnThePlatform) {
  EXPECT_THAT(Plan(SelectWindowsSql("*", WindowScope::kPlatform)),
              AllOf(HasSubstr("SEARCH telemetry_windows USING INDEX telemetry_windows_by_platform (platform=?)"),
                    Not(HasSubstr("SCAN"))));
  EXPECT_THAT(Plan(CountWindowsSql(WindowScope::kPlatform)),
              AllOf(HasSubstr("SEARCH telemetry_windows USING COVERING INDEX telemetry_windows_by_platform "
                              "(platform=?)"),
                    Not(HasSubstr("SCAN"))));
}

TEST_F(FilteredReadsTest, JobsInOneStateAreSearchedOnTheirState) {
  EXPECT_THAT(Plan(SelectJobsSql("*", JobScope::kOneState)),
              AllOf(HasSubstr("SEARCH jobs USING INDEX jobs_by_state (state=?)"), Not(HasSubstr("SCAN"))));
}

TEST_F(FilteredReadsTest, TheBehavioursALibraryIsBuiltFromAreSearchedOnTheirLabels) {
  for (std::size_t labels : {1u, 2u}) {
    EXPECT_THAT(Plan(SelectBehavioursWithWindowsSql("*", labels)),
                AllOf(HasSubstr("SEARCH behaviours USING INDEX behaviours_by_label (platform=? AND label=?)"),
                      Not(HasSubstr("SCAN"))))
        << labels << " labels";
  }
}

}  // namespace
}  // namespace comot
