// Opening, pragmas and schema migrations, against real files.
#include "storage/schema.h"

#include <array>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "storage/store.h"
#include "storage/store_test_support.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

std::int64_t UserVersion(const std::filesystem::path& path) {
  Result<Database> database = Database::Open(path);
  EXPECT_TRUE(database.ok()) << database.status().message();
  if (!database.ok()) return -1;
  Result<std::int64_t> version = database->QueryInt("PRAGMA user_version");
  EXPECT_TRUE(version.ok()) << version.status().message();
  return version.ok() ? *version : -1;
}

std::int64_t TableCount(Database& database) {
  Result<std::int64_t> count = database.QueryInt("SELECT COUNT(*) FROM sqlite_schema WHERE type = 'table'");
  EXPECT_TRUE(count.ok()) << count.status().message();
  return count.ok() ? *count : -1;
}

TEST(Schema, OpeningAnEmptyFileMigratesToTheLatestVersion) {
  TestTempDir dir;
  const std::filesystem::path path = dir.path() / "fresh" / "nested" / "comot.db";  // directories are created
  {
    Result<std::unique_ptr<Store>> store = Store::Open(path);
    ASSERT_TRUE(store.ok()) << store.status().message();
    Result<StorageSettings> settings = (*store)->Settings();
    ASSERT_TRUE(settings.ok());
    EXPECT_EQ(settings->schema_version, static_cast<int>(SchemaMigrations().size()));
    EXPECT_GE(settings->schema_version, 1);
  }
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_EQ(UserVersion(path), static_cast<std::int64_t>(SchemaMigrations().size()));

  Result<Database> database = Database::Open(path);
  ASSERT_TRUE(database.ok());
  for (const char* table : {"platforms", "behaviours", "telemetry_windows", "library_versions", "active_versions",
                            "growth_history", "jobs", "artefacts"}) {
    Result<std::int64_t> found = database->QueryInt(
        std::string("SELECT COUNT(*) FROM sqlite_schema WHERE type = 'table' AND name = '") + table + "'");
    ASSERT_TRUE(found.ok());
    EXPECT_EQ(*found, 1) << table;
  }
}

TEST(Schema, ReopeningAMigratedFileChangesNothing) {
  TestTempDir dir;
  const std::filesystem::path path = dir.path() / "comot.db";
  {
    Result<std::unique_ptr<Store>> store = Store::Open(path);
    ASSERT_TRUE(store.ok());
    ASSERT_TRUE((*store)->CreatePlatform({"pioneer3dx", "{}", "[]", 0}).ok());
  }
  Result<Database> before = Database::Open(path);
  ASSERT_TRUE(before.ok());
  const std::int64_t tables = TableCount(*before);
  Result<std::unique_ptr<Store>> reopened = Store::Open(path);
  ASSERT_TRUE(reopened.ok()) << reopened.status().message();
  EXPECT_EQ(TableCount(*before), tables);
  EXPECT_EQ(UserVersion(path), static_cast<std::int64_t>(SchemaMigrations().size()));
  EXPECT_TRUE((*reopened)->GetPlatform("pioneer3dx").ok());
}

TEST(Schema, AFileFromANewerComotIsRefused) {
  TestTempDir dir;
  const std::filesystem::path path = dir.path() / "comot.db";
  {
    Result<Database> database = Database::Open(path);
    ASSERT_TRUE(database.ok());
    const std::size_t newer = SchemaMigrations().size() + 1;
    ASSERT_TRUE(database->Exec("PRAGMA user_version = " + std::to_string(newer)).ok());
  }
  Result<std::unique_ptr<Store>> store = Store::Open(path);
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(store.status().message(), HasSubstr("newer than this build of comot knows"));
  EXPECT_THAT(store.status().message(), HasSubstr(path.string()));
}

TEST(Schema, TheConnectionRunsWithTheRequiredPragmas) {
  TestTempDir dir;
  Result<std::unique_ptr<Store>> store = Store::Open(dir.path() / "comot.db");
  ASSERT_TRUE(store.ok());
  Result<StorageSettings> settings = (*store)->Settings();
  ASSERT_TRUE(settings.ok()) << settings.status().message();
  EXPECT_EQ(settings->journal_mode, "wal");
  EXPECT_EQ(settings->synchronous, 2);  // FULL
  EXPECT_TRUE(settings->foreign_keys);
  EXPECT_EQ(settings->busy_timeout_ms, 5000);
  // WAL is a property of the file: another connection sees it too.
  Result<Database> other = Database::Open(dir.path() / "comot.db");
  ASSERT_TRUE(other.ok());
  Result<std::string> journal_mode = other->QueryText("PRAGMA journal_mode");
  ASSERT_TRUE(journal_mode.ok());
  EXPECT_EQ(*journal_mode, "wal");
}

TEST(Schema, AFailingMigrationStepLeavesTheFileAtThePreviousVersion) {
  TestTempDir dir;
  Result<Database> database = Database::Open(dir.path() / "steps.db");
  ASSERT_TRUE(database.ok());
  const std::array<Migration, 2> steps = {{
      {"first", "CREATE TABLE first_step (a INTEGER);"},
      {"second", "CREATE TABLE second_step (b INTEGER); INSERT INTO no_such_table VALUES (1);"},
  }};
  const Status failed = ApplyMigrations(*database, steps);
  ASSERT_FALSE(failed.ok());
  EXPECT_THAT(failed.message(), HasSubstr("schema migration 2 (second) failed"));
  EXPECT_THAT(failed.message(), HasSubstr("no_such_table"));
  Result<std::int64_t> version = database->QueryInt("PRAGMA user_version");
  ASSERT_TRUE(version.ok());
  EXPECT_EQ(*version, 1);
  Result<std::int64_t> second = database->QueryInt("SELECT COUNT(*) FROM sqlite_schema WHERE name = 'second_step'");
  ASSERT_TRUE(second.ok());
  EXPECT_EQ(*second, 0);  // the failed step's first statement was rolled back with it

  // Fixing the step and applying again resumes at step 2 (step 1 is not re-run, which would fail).
  const std::array<Migration, 2> fixed = {{steps[0], {"second", "CREATE TABLE second_step (b INTEGER);"}}};
  ASSERT_TRUE(ApplyMigrations(*database, fixed).ok());
  version = database->QueryInt("PRAGMA user_version");
  ASSERT_TRUE(version.ok());
  EXPECT_EQ(*version, 2);
}

// A file written by the first release (schema version 1) opens with its data intact: behaviour ids
// and the windows that reference them survive the behaviours table's rebuild, the new counters start
// at the real counts, and foreign keys are enforced again afterwards.
TEST(Schema, AVersionOneFileWithDataMigratesKeepingEveryRow) {
  TestTempDir dir;
  const std::filesystem::path path = dir.path() / "comot.db";
  {
    Result<Database> database = Database::Open(path);
    ASSERT_TRUE(database.ok());
    ASSERT_TRUE(ApplyMigrations(*database, SchemaMigrations().first(1)).ok());
    ASSERT_TRUE(database
                    ->Exec(R"sql(
      INSERT INTO platforms VALUES ('pioneer3dx', '{}', '{}', 1), ('spherobolt', '{}', '{}', 1);
      INSERT INTO behaviours VALUES
        (7, 'pioneer3dx', 'PR1', 'preset', 'random', 0,0,0,0,0,0,0,0,0,0,0, 1),
        (9, 'pioneer3dx', 'PC1', 'tuned', 'collective', 0,0,0,0,0,0,0,0,0,0,0, 1);
      INSERT INTO telemetry_windows (platform, behaviour_id, gateway_id, sequence, robots, frames, tick_seconds,
                                     label, frames_blob, received_at) VALUES
        ('pioneer3dx', 7, 'gw', 1, 1, 1, 0.1, NULL, zeroblob(16), 1),
        ('pioneer3dx', 7, 'gw', 2, 1, 1, 0.1, NULL, zeroblob(16), 1),
        ('pioneer3dx', 9, 'gw', 3, 1, 1, 0.1, NULL, zeroblob(16), 1),
        ('pioneer3dx', NULL, 'gw', 4, 1, 1, 0.1, NULL, zeroblob(16), 1);
      INSERT INTO library_versions VALUES ('pioneer3dx', 1, 1,
        '{"balance": "robot_share", "source_structured_share": 0.3,
          "metrics": {"build_seconds": 0.2, "robot_rows": 960, "mean_config_kld": 1.5, "mean_feature_kld": 2.5}}',
        'robust', 'recognition', 'same_name', 'stats', 1, 1, 'rebuild', NULL, '');
    )sql")
                    .ok());
  }
  Result<std::unique_ptr<Store>> store = Store::Open(path);
  ASSERT_TRUE(store.ok()) << store.status().message();
  EXPECT_EQ(UserVersion(path), static_cast<std::int64_t>(SchemaMigrations().size()));
  Result<PlatformRecord> pioneer = (*store)->GetPlatform("pioneer3dx");
  ASSERT_TRUE(pioneer.ok());
  EXPECT_EQ(pioneer->window_count, 4);
  EXPECT_EQ(pioneer->behaviours.random, 1);
  EXPECT_EQ(pioneer->behaviours.collective, 1);
  EXPECT_EQ((*store)->GetPlatform("spherobolt")->window_count, 0);
  EXPECT_EQ((*store)->GetBehaviour(7)->window_count, 2);
  EXPECT_EQ((*store)->GetBehaviour(9)->window_count, 1);
  Result<LibraryVersionRecord> library = (*store)->GetLibraryVersion("pioneer3dx", 1);
  ASSERT_TRUE(library.ok()) << library.status().message();
  EXPECT_EQ(library->balance, "robot_share");
  EXPECT_EQ(library->source_structured_share, 0.3);
  EXPECT_EQ(library->build_seconds, 0.2);
  EXPECT_EQ(library->robot_rows, 960);
  EXPECT_EQ(library->mean_parameter_kld, 1.5);
  EXPECT_EQ(library->mean_feature_kld, 2.5);
  EXPECT_EQ(library->window_count, 0);  // not recorded by version 1
  Result<std::vector<TelemetryWindow>> windows = (*store)->ListWindows("pioneer3dx", 7);
  ASSERT_TRUE(windows.ok());
  EXPECT_EQ(windows->size(), 2u);

  // The new origin is accepted, the counters move with new windows, references are enforced.
  Result<BehaviourRecord> sampled =
      (*store)->AddBehaviour({0, "pioneer3dx", "S1", "sampled", "random", SwarmParams{}, 0});
  ASSERT_TRUE(sampled.ok()) << sampled.status().message();
  EXPECT_GT(sampled->id, 9);
  EXPECT_TRUE((*store)->Settings()->foreign_keys);  // switched back on after the rebuild
  Result<Database> raw = Database::Open(path);
  ASSERT_TRUE(raw.ok());
  ASSERT_TRUE(raw->Exec("PRAGMA foreign_keys = ON").ok());
  EXPECT_FALSE(raw->Exec("INSERT INTO telemetry_windows (platform, behaviour_id, gateway_id, sequence, robots, "
                         "frames, tick_seconds, label, frames_blob, received_at) VALUES "
                         "('pioneer3dx', 12345, 'gw', 5, 1, 1, 0.1, NULL, zeroblob(16), 1)")
                   .ok());
  ASSERT_TRUE(raw->Exec("INSERT INTO telemetry_windows (platform, behaviour_id, gateway_id, sequence, robots, "
                        "frames, tick_seconds, label, frames_blob, received_at) VALUES "
                        "('pioneer3dx', 9, 'gw', 5, 1, 1, 0.1, NULL, zeroblob(16), 1)")
                  .ok());
  EXPECT_EQ((*store)->GetBehaviour(9)->window_count, 2);
  EXPECT_EQ((*store)->GetPlatform("pioneer3dx")->window_count, 5);
  // The immutability the migration lifted for its backfill is back.
  EXPECT_THAT(raw->Exec("UPDATE library_versions SET note = 'x'").message(), HasSubstr("immutable"));
}

// A version-2 file: its library versions take their configuration transfer from their documents
// (algorithm1 when a document does not say), its growth steps read as unverified collective ones
// with the library fraction their metrics recorded, and both tables stay immutable.
TEST(Schema, AVersionTwoFileMigratesItsVersionsAndGrowthSteps) {
  TestTempDir dir;
  const std::filesystem::path path = dir.path() / "comot.db";
  {
    Result<Database> database = Database::Open(path);
    ASSERT_TRUE(database.ok());
    ASSERT_TRUE(ApplyMigrations(*database, SchemaMigrations().first(2)).ok());
    ASSERT_TRUE(database
                    ->Exec(R"sql(
      INSERT INTO platforms (name, description_json, presets_json, created_at) VALUES ('spherobolt', '{}', '{}', 1);
      INSERT INTO library_versions (platform, version, created_at, library_json, transfer_mode, feature_view,
                                    selection, source_statistics_id, random_count, collective_count, origin, note)
        VALUES ('spherobolt', 1, 1, '{"configuration": "bounds"}', 'robust', 'recognition', 'same_name', 's', 6, 0,
                'rebuild', ''),
               ('spherobolt', 2, 2, '{}', 'robust', 'recognition', 'same_name', 's', 6, 1, 'grow', '');
      INSERT INTO growth_history (platform, iteration, library_version, random_count, collective_count,
                                  metrics_json, created_at)
        VALUES ('spherobolt', 1, 2, 6, 1, '{"tuned_structured_fraction": 0.375}', 2);
    )sql")
                    .ok());
  }
  Result<std::unique_ptr<Store>> store = Store::Open(path);
  ASSERT_TRUE(store.ok()) << store.status().message();
  EXPECT_EQ((*store)->GetLibraryVersion("spherobolt", 1)->configuration, "bounds");
  EXPECT_EQ((*store)->GetLibraryVersion("spherobolt", 2)->configuration, "algorithm1");
  const std::vector<GrowthRecord> steps = *(*store)->ListGrowth("spherobolt");
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].label, "collective");
  EXPECT_FALSE(steps[0].ground_truth_share.has_value());
  EXPECT_EQ(steps[0].library_structured_fraction, 0.375);
  EXPECT_FALSE(steps[0].explored);
  Result<Database> raw = Database::Open(path);
  ASSERT_TRUE(raw.ok());
  EXPECT_THAT(raw->Exec("UPDATE library_versions SET configuration = 'grounded'").message(), HasSubstr("immutable"));
  EXPECT_THAT(raw->Exec("UPDATE growth_history SET explored = 1").message(), HasSubstr("append-only"));
}

TEST(Schema, AnUnopenablePathIsReportedWithThePath) {
  TestTempDir dir;
  const std::filesystem::path blocker = dir.path() / "file";
  { std::ofstream(blocker) << "x"; }
  Result<std::unique_ptr<Store>> store = Store::Open(blocker / "comot.db");  // parent is a regular file
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(store.status().message(), HasSubstr((blocker / "comot.db").string()));
}

// Version 4: jobs an earlier release marked failed at a restart become interrupted; real failures
// and every other row stay as they were, and library versions still name their jobs.
TEST(Schema, AVersionThreeFileMarksJobsItsRestartsFailedInterrupted) {
  TestTempDir dir;
  const std::filesystem::path path = dir.path() / "comot.db";
  {
    Result<Database> database = Database::Open(path);
    ASSERT_TRUE(database.ok());
    ASSERT_TRUE(ApplyMigrations(*database, SchemaMigrations().first(3)).ok());
    ASSERT_TRUE(database
                    ->Exec(R"sql(
      INSERT INTO platforms VALUES ('pioneer3dx', '{}', '{}', 1, 0);
      INSERT INTO jobs VALUES
        ('restarted', 'grow', 'pioneer3dx', 'failed', 0.5, 'interrupted by server restart', '{}', 'null', 1, 2),
        ('broken', 'grow', 'pioneer3dx', 'failed', 0.2, 'gateway left', '{}', 'null', 1, 2),
        ('done', 'grow', 'pioneer3dx', 'succeeded', 1, 'balanced', '{}', '{}', 1, 2);
    )sql")
                    .ok());
  }
  Result<std::unique_ptr<Store>> store = Store::Open(path);
  ASSERT_TRUE(store.ok()) << store.status().message();
  EXPECT_EQ(UserVersion(path), static_cast<std::int64_t>(SchemaMigrations().size()));
  EXPECT_EQ((*store)->GetJob("restarted")->state, "interrupted");
  EXPECT_EQ((*store)->GetJob("restarted")->progress, 0.5);
  EXPECT_EQ((*store)->GetJob("broken")->state, "failed");
  EXPECT_EQ((*store)->GetJob("done")->state, "succeeded");
  EXPECT_EQ((*store)->ListJobs("interrupted")->size(), 1u);
}

}  // namespace
}  // namespace comot
