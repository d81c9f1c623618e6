// LibraryManager: a one-shot rebuild from ingested Sphero telemetry, immutable versions and rollback,
// export/import round trips and their rejections, and persistence across a restart.
#include "server/core/library_manager.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "engine/platform/trajectory_features.h"
#include "server/core/core_test_support.h"
#include "server/core/stored_frames.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

class LibraryTest : public CoreTest {
 protected:
  LibraryManager& libraries() { return core().libraries(); }

  int Rebuild(bool activate = true) {
    Result<LibraryVersionInfo> built = libraries().RebuildLibrary(kSphero, {}, activate);
    EXPECT_TRUE(built.ok()) << built.status().message();
    return built.ok() ? built->record.version : 0;
  }
  size_t Versions() { return libraries().ListLibraryVersions(kSphero)->size(); }
};

TEST_F(LibraryTest, RebuildNeedsLabelledTelemetry) {
  const Status s = libraries().RebuildLibrary(kSphero, {}, true).status();
  EXPECT_EQ(s.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(s.message(), HasSubstr("no robot data"));
  EXPECT_EQ(libraries().RebuildLibrary("roomba", {}, true).status().code(), Status::Code::kNotFound);
  EXPECT_EQ(Versions(), 0u);
}

TEST_F(LibraryTest, ARebuildFromThePresetTelemetryBecomesTheActiveVersionOne) {
  IngestPresetWindows();
  // An unlabelled behaviour's telemetry is not robot data for a library.
  TelemetryWindowInput unlabelled = PresetWindow("SR1", 100);
  unlabelled.behaviour_id.reset();
  unlabelled.params = Behaviour(kSphero, "SR1").params;
  (*unlabelled.params)[Param::kRs] = 50;
  ASSERT_TRUE(core().telemetry().IngestWindow(unlabelled).ok());

  Result<LibraryVersionInfo> built = libraries().RebuildLibrary(kSphero, {}, true);
  ASSERT_TRUE(built.ok()) << built.status().message();
  EXPECT_EQ(built->record.version, 1);
  EXPECT_TRUE(built->active);
  EXPECT_EQ(built->record.origin, "rebuild");
  EXPECT_EQ(built->record.random_count, 6);
  EXPECT_EQ(built->record.collective_count, 6);
  EXPECT_EQ(built->record.source_statistics_id, BundledArtefacts().source_statistics_id);
  EXPECT_EQ(built->record.mode, "robust");
  EXPECT_EQ(*core().platforms().GetPlatform(kSphero)->active_version, 1);

  Result<LibraryVersionDetail> active = libraries().GetLibraryVersion(kSphero, std::nullopt);
  ASSERT_TRUE(active.ok()) << active.status().message();
  EXPECT_EQ(active->info.record.version, 1);
  EXPECT_EQ(active->library->random_behaviours, 6);
  EXPECT_EQ(active->library->collective_behaviours, 6);
  EXPECT_EQ(active->library->metrics.robot_rows, 12 * kTestTicks * 3);

  // Without activation a new version is stored but the active one keeps serving.
  const int second = Rebuild(/*activate=*/false);
  EXPECT_EQ(second, 2);
  EXPECT_EQ(*core().platforms().GetPlatform(kSphero)->active_version, 1);
  EXPECT_FALSE(libraries().GetLibraryVersion(kSphero, 2)->info.active);
}

// A rebuild's robot data is every behaviour labelled random or collective that has telemetry, by id,
// with its windows in the order they were stored, and nothing else however the platform's telemetry
// is spread: the rebuilt library is the one BuildLibrary makes from exactly that.
TEST_F(LibraryTest, ARebuildIsBuiltFromEveryLabelledBehavioursWindowsInStoredOrderAndNothingElse) {
  IngestPresetWindows();
  ASSERT_TRUE(core().telemetry().IngestWindow(PresetWindow("SR1", 101, 7)).ok());
  ASSERT_TRUE(core().telemetry().IngestWindow(PresetWindow("SC1", 102, 8)).ok());
  TelemetryWindowInput unlabelled = PresetWindow("SR2", 103);
  unlabelled.behaviour_id.reset();
  unlabelled.params = Behaviour(kSphero, "SR2").params;
  (*unlabelled.params)[Param::kRs] = 50;
  ASSERT_TRUE(core().telemetry().IngestWindow(unlabelled).ok());
  ASSERT_TRUE(store().AddBehaviour({0, std::string(kSphero), "never-run", "tuned", "collective", {}, 0}).ok());

  RobotDataset expected;
  const std::vector<TelemetryWindow> all_windows = *store().ListWindows(kSphero);
  for (const BehaviourRecord& b : *store().ListBehaviours(kSphero)) {
    if (b.label == "unlabelled") continue;
    RobotBehaviour robot{b.name, b.label == "collective", b.params, {}};
    for (const TelemetryWindow& window : all_windows) {
      if (window.behaviour_id != b.id) continue;
      const std::vector<double> rows = TrajectoryFeatures(*DecodeWindowTrajectory(window), b.params);
      robot.raw_rows.insert(robot.raw_rows.end(), rows.begin(), rows.end());
    }
    if (!robot.raw_rows.empty()) expected.behaviours.push_back(std::move(robot));
  }
  ASSERT_EQ(expected.behaviours.size(), 12u);
  Result<TransferLibrary> want =
      BuildLibrary(BundledArtefacts().source_statistics, expected, *core().platforms().Description(kSphero), {});
  ASSERT_TRUE(want.ok()) << want.status().message();

  Result<LibraryVersionInfo> built = libraries().RebuildLibrary(kSphero, {}, true);
  ASSERT_TRUE(built.ok()) << built.status().message();
  EXPECT_EQ(built->record.window_count, 14);
  TransferLibrary rebuilt = *libraries().GetLibraryVersion(kSphero, built->record.version)->library;
  rebuilt.metrics.build_seconds = want->metrics.build_seconds;  // the one field a clock decides
  EXPECT_EQ(rebuilt.ToJson(), want->ToJson());
}

TEST_F(LibraryTest, OptionsWhoseViewTheKnowledgeBaseCannotReadAreRefused) {
  IngestPresetWindows();
  LibraryOptions options;
  options.view = FeatureView::kRecognition7;
  const Status s = libraries().RebuildLibrary(kSphero, options, true).status();
  EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(s.message(), HasSubstr("options.view"));
  EXPECT_EQ(Versions(), 0u);
}

TEST_F(LibraryTest, RollbackMovesOnlyTheActivePointer) {
  IngestPresetWindows();
  Rebuild();
  LibraryOptions paper;
  paper.transfer.mode = TransferMode::kPaper;
  ASSERT_TRUE(libraries().RebuildLibrary(kSphero, paper, true).ok());
  const std::string v1_json = libraries().ExportLibrary(kSphero, 1)->library_json;

  Result<ActivationChange> rollback = libraries().SetActiveVersion(kSphero, 1);
  ASSERT_TRUE(rollback.ok()) << rollback.status().message();
  EXPECT_EQ(rollback->previous_version, 2);
  EXPECT_EQ(rollback->active.record.version, 1);
  EXPECT_EQ(libraries().GetLibraryVersion(kSphero, std::nullopt)->info.record.version, 1);
  EXPECT_EQ(libraries().ExportLibrary(kSphero, std::nullopt)->library_json, v1_json);
  Result<std::vector<LibraryVersionInfo>> versions = libraries().ListLibraryVersions(kSphero);
  ASSERT_EQ(versions->size(), 2u);
  EXPECT_TRUE((*versions)[0].active);
  EXPECT_FALSE((*versions)[1].active);
  EXPECT_EQ((*versions)[1].record.mode, "paper");
  EXPECT_EQ(libraries().GetLibraryVersion(kSphero, 2)->library->options.transfer.mode, TransferMode::kPaper);
  EXPECT_EQ(libraries().GetLibraryVersion(kSphero, 1)->library->options.transfer.mode, TransferMode::kRobust);

  EXPECT_EQ(libraries().SetActiveVersion(kSphero, 9).status().code(), Status::Code::kNotFound);
  EXPECT_EQ(libraries().GetLibraryVersion(kSphero, std::nullopt)->info.record.version, 1);
}

TEST_F(LibraryTest, ExportThenImportGivesTheIdenticalLibraryAsANewVersion) {
  IngestPresetWindows();
  Rebuild();
  Result<ExportedLibrary> exported = libraries().ExportLibrary(kSphero, std::nullopt);
  ASSERT_TRUE(exported.ok());
  EXPECT_EQ(exported->version, 1);

  Result<LibraryVersionInfo> imported = libraries().ImportLibrary(kSphero, exported->library_json, true);
  ASSERT_TRUE(imported.ok()) << imported.status().message();
  EXPECT_EQ(imported->record.version, 2);
  EXPECT_EQ(imported->record.origin, "import");
  EXPECT_TRUE(imported->active);
  EXPECT_EQ(libraries().ExportLibrary(kSphero, 2)->library_json, exported->library_json);
  EXPECT_EQ(imported->record.random_count, 6);
}

TEST_F(LibraryTest, ABadImportIsRefusedAndStoresNothing) {
  IngestPresetWindows();
  Rebuild();
  const std::string exported = libraries().ExportLibrary(kSphero, 1)->library_json;

  const Status not_json = libraries().ImportLibrary(kSphero, "{\"platform\": ", true).status();
  EXPECT_EQ(not_json.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(not_json.message(), HasSubstr("library_json: "));

  nlohmann::json truncated = nlohmann::json::parse(exported);
  truncated.erase("config_r2b");
  EXPECT_EQ(libraries().ImportLibrary(kSphero, truncated.dump(), true).status().code(), Status::Code::kInvalidArgument);

  const Status other_platform = libraries().ImportLibrary("pioneer3dx", exported, true).status();
  EXPECT_EQ(other_platform.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(other_platform.message(), HasSubstr("library of platform 'spherobolt', not 'pioneer3dx'"));

  nlohmann::json other_source = nlohmann::json::parse(exported);
  other_source["source_statistics_id"] = "0123456789abcdef";
  const Status mismatch = libraries().ImportLibrary(kSphero, other_source.dump(), true).status();
  EXPECT_EQ(mismatch.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(mismatch.message(), HasSubstr("source statistics 0123456789abcdef"));

  EXPECT_EQ(libraries().ImportLibrary("roomba", exported, true).status().code(), Status::Code::kNotFound);
  EXPECT_EQ(Versions(), 1u);
  EXPECT_EQ(libraries().ListLibraryVersions("pioneer3dx")->size(), 0u);
}

TEST_F(LibraryTest, VersionsPersistAcrossARestart) {
  IngestPresetWindows();
  Rebuild();
  Rebuild();
  ASSERT_TRUE(libraries().SetActiveVersion(kSphero, 1).ok());
  const std::string v2 = libraries().ExportLibrary(kSphero, 2)->library_json;
  Restart();
  EXPECT_EQ(Versions(), 2u);
  EXPECT_EQ(libraries().GetLibraryVersion(kSphero, std::nullopt)->info.record.version, 1);
  EXPECT_EQ(libraries().ExportLibrary(kSphero, 2)->library_json, v2);
  EXPECT_EQ(core().platforms().GetPlatform(kSphero)->window_count, 12);
  EXPECT_TRUE(libraries().GrowthHistory(kSphero)->empty());
  EXPECT_EQ(libraries().GetLibraryVersion("pioneer3dx", std::nullopt).status().code(), Status::Code::kNotFound);
}

}  // namespace
}  // namespace comot
