// Platforms, behaviours, seeding, artefacts and persistence across a reopen.
#include "storage/store.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "data/bundled_data.h"
#include "storage/store_test_support.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

TEST_F(StoreTest, PlatformsAreCreatedListedAndFound) {
  Result<PlatformRecord> created = store().CreatePlatform({"spherobolt", R"({"robots": 3})", "[1]", 0});
  ASSERT_TRUE(created.ok()) << created.status().message();
  EXPECT_EQ(created->created_at_ms, now_ms_.load());
  CreatePlatform("pioneer3dx");

  Result<PlatformRecord> found = store().GetPlatform("spherobolt");
  ASSERT_TRUE(found.ok());
  EXPECT_EQ(found->description_json, R"({"robots": 3})");
  EXPECT_EQ(found->presets_json, "[1]");
  EXPECT_EQ(found->created_at_ms, now_ms_.load());

  Result<std::vector<PlatformRecord>> all = store().ListPlatforms();
  ASSERT_TRUE(all.ok());
  ASSERT_EQ(all->size(), 2u);
  EXPECT_EQ((*all)[0].name, "pioneer3dx");
  EXPECT_EQ((*all)[1].name, "spherobolt");

  Result<PlatformRecord> missing = store().GetPlatform("roomba");
  EXPECT_EQ(missing.status().code(), Status::Code::kNotFound);
  EXPECT_THAT(missing.status().message(), HasSubstr("platform 'roomba' not found"));
}

TEST_F(StoreTest, ADuplicatePlatformIsAlreadyExists) {
  CreatePlatform("pioneer3dx");
  Result<PlatformRecord> again = store().CreatePlatform({"pioneer3dx", "{}", "[]", 0});
  EXPECT_EQ(again.status().code(), Status::Code::kAlreadyExists);
  EXPECT_THAT(again.status().message(), HasSubstr("platform 'pioneer3dx' already exists"));
}

TEST_F(StoreTest, IllFormedPlatformsAreRejectedNamingTheField) {
  for (const char* name : {"", "Pioneer", "has space", "dot.ted", "x/y"}) {
    Result<PlatformRecord> bad = store().CreatePlatform({name, "{}", "[]", 0});
    EXPECT_EQ(bad.status().code(), Status::Code::kInvalidArgument) << name;
    EXPECT_THAT(bad.status().message(), HasSubstr("platform name")) << name;
  }
  EXPECT_FALSE(store().CreatePlatform({std::string(65, 'a'), "{}", "[]", 0}).ok());
  EXPECT_TRUE(store().CreatePlatform({std::string(64, 'a'), "{}", "[]", 0}).ok());
  EXPECT_TRUE(store().CreatePlatform({"a-b_9", "{}", "[]", 0}).ok());

  Result<PlatformRecord> bad_json = store().CreatePlatform({"sphero", "{not json", "[]", 0});
  EXPECT_EQ(bad_json.status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(bad_json.status().message(), HasSubstr("description_json must be valid JSON"));
  EXPECT_EQ(store().GetPlatform("sphero").status().code(), Status::Code::kNotFound);
}

TEST_F(StoreTest, BehavioursKeepTheirParametersAndAreUniquePerPlatform) {
  CreatePlatform("pioneer3dx");
  CreatePlatform("spherobolt");
  const SwarmParams params = TestParams(0.3);
  Result<BehaviourRecord> added = store().AddBehaviour({0, "pioneer3dx", "tuned-1", "tuned", "collective", params, 0});
  ASSERT_TRUE(added.ok()) << added.status().message();
  EXPECT_GT(added->id, 0);

  Result<BehaviourRecord> found = store().GetBehaviour(added->id);
  ASSERT_TRUE(found.ok());
  EXPECT_EQ(found->params, params);
  EXPECT_EQ(found->name, "tuned-1");
  EXPECT_EQ(found->origin, "tuned");
  EXPECT_EQ(found->label, "collective");
  EXPECT_EQ(found->platform, "pioneer3dx");

  Result<BehaviourRecord> duplicate =
      store().AddBehaviour({0, "pioneer3dx", "tuned-1", "tuned", "random", TestParams(), 0});
  EXPECT_EQ(duplicate.status().code(), Status::Code::kAlreadyExists);
  EXPECT_THAT(duplicate.status().message(), HasSubstr("behaviour 'tuned-1' already exists on platform 'pioneer3dx'"));
  // The same name on another platform is a different behaviour.
  EXPECT_TRUE(store().AddBehaviour({0, "spherobolt", "tuned-1", "tuned", "random", TestParams(), 0}).ok());

  // Each parameter is in the column of its name, so other tools can query them.
  Result<Database> raw = Database::Open(db_path());
  ASSERT_TRUE(raw.ok());
  for (int i = 0; i < kParamCount; ++i) {
    std::string column(kParamNames[static_cast<std::size_t>(i)]);
    for (char& c : column) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    Result<Statement> query = raw->Prepare("SELECT " + column + " FROM behaviours WHERE id = ?");
    ASSERT_TRUE(query.ok()) << query.status().message();
    query->BindAll(added->id);
    ASSERT_TRUE(*query->Step());
    EXPECT_EQ(query->ColumnDouble(0), params.values[static_cast<std::size_t>(i)]) << column;
  }

  Result<std::vector<BehaviourRecord>> listed = store().ListBehaviours("pioneer3dx");
  ASSERT_TRUE(listed.ok());
  ASSERT_EQ(listed->size(), 1u);
  EXPECT_EQ((*listed)[0].id, added->id);
  EXPECT_EQ(store().GetBehaviour(added->id + 100).status().code(), Status::Code::kNotFound);
  EXPECT_EQ(store().ListBehaviours("roomba").status().code(), Status::Code::kNotFound);
}

// A growth step stores the behaviour it tunes before the robots run it and labels it with the
// run's verdict afterwards: once, from unlabelled, and the platform's counts follow.
TEST_F(StoreTest, AnUnlabelledBehaviourIsLabelledOnce) {
  CreatePlatform("pioneer3dx");
  Result<BehaviourRecord> tuned = store().AddBehaviour({0, "pioneer3dx", "tuned-1", "tuned", "unlabelled", TestParams(), 0});
  ASSERT_TRUE(tuned.ok());
  EXPECT_EQ(store().GetPlatform("pioneer3dx")->behaviours.unlabelled, 1);
  EXPECT_THAT(store().LabelBehaviour(tuned->id, "unlabelled").status().message(),
              HasSubstr("must be one of random, collective"));
  EXPECT_EQ(store().LabelBehaviour(tuned->id, "swarm").status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(store().LabelBehaviour(tuned->id + 100, "random").status().code(), Status::Code::kNotFound);

  Result<BehaviourRecord> labelled = store().LabelBehaviour(tuned->id, "random");
  ASSERT_TRUE(labelled.ok()) << labelled.status().message();
  EXPECT_EQ(labelled->label, "random");
  EXPECT_EQ(store().GetBehaviour(tuned->id)->label, "random");
  EXPECT_EQ(store().GetPlatform("pioneer3dx")->behaviours.unlabelled, 0);
  EXPECT_EQ(store().GetPlatform("pioneer3dx")->behaviours.random, 1);

  const Status again = store().LabelBehaviour(tuned->id, "collective").status();
  EXPECT_EQ(again.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(again.message(), HasSubstr("already labelled random"));
  EXPECT_EQ(store().GetBehaviour(tuned->id)->label, "random");
}

TEST_F(StoreTest, InvalidBehavioursAreRejectedNamingTheField) {
  CreatePlatform("pioneer3dx");
  const auto add = [&](BehaviourRecord behaviour) { return store().AddBehaviour(std::move(behaviour)).status(); };
  const BehaviourRecord good{0, "pioneer3dx", "b", "tuned", "random", TestParams(), 0};

  BehaviourRecord bad = good;
  bad.origin = "guessed";
  EXPECT_THAT(add(bad).message(), HasSubstr("origin 'guessed' must be one of preset, sampled, tuned, telemetry"));
  bad = good;
  bad.label = "swarming";
  EXPECT_THAT(add(bad).message(), HasSubstr("label 'swarming' must be one of random, collective, unlabelled"));
  bad = good;
  bad.params[Param::kVmax] = std::numeric_limits<double>::infinity();
  EXPECT_THAT(add(bad).message(), HasSubstr("params.Vmax must be finite"));
  bad = good;
  bad.params[Param::kRs] = std::nan("");
  EXPECT_EQ(add(bad).code(), Status::Code::kInvalidArgument);
  bad = good;
  bad.name = "";
  EXPECT_THAT(add(bad).message(), HasSubstr("behaviour name must not be empty"));
  bad = good;
  bad.platform = "roomba";
  EXPECT_EQ(add(bad).code(), Status::Code::kNotFound);

  Result<std::vector<BehaviourRecord>> listed = store().ListBehaviours("pioneer3dx");
  ASSERT_TRUE(listed.ok());
  EXPECT_TRUE(listed->empty());
}

std::vector<SeedPlatform> BundledSeeds() {
  Result<std::vector<Preset>> presets = ParsePresets(embedded::PresetsJson());
  EXPECT_TRUE(presets.ok()) << presets.status().message();
  std::vector<SeedPlatform> seeds;
  for (const char* name : {"pioneer3dx", "spherobolt"}) {
    SeedPlatform seed{name, R"({"name": ")" + std::string(name) + R"("})", "{}", {}};
    for (const Preset& preset : *presets) {
      if (preset.platform == name) seed.presets.push_back(preset);
    }
    seeds.push_back(std::move(seed));
  }
  return seeds;
}

TEST_F(StoreTest, SeedingCreatesThePaperPlatformsWithTheirPresetsOnce) {
  const std::vector<SeedPlatform> seeds = BundledSeeds();
  Result<int> created = store().SeedPlatforms(seeds);
  ASSERT_TRUE(created.ok()) << created.status().message();
  EXPECT_EQ(*created, 2);

  Result<std::vector<BehaviourRecord>> pioneer = store().ListBehaviours("pioneer3dx");
  ASSERT_TRUE(pioneer.ok());
  ASSERT_EQ(pioneer->size(), 12u);  // PR1-6, PC1-6
  for (const BehaviourRecord& behaviour : *pioneer) {
    EXPECT_EQ(behaviour.origin, "preset");
    EXPECT_EQ(behaviour.label, behaviour.name.starts_with("PC") ? "collective" : "random") << behaviour.name;
  }
  const Preset* pr1 = nullptr;
  for (const Preset& preset : seeds[0].presets) {
    if (preset.name == "PR1") pr1 = &preset;
  }
  ASSERT_NE(pr1, nullptr);
  const auto stored_pr1 = std::find_if(pioneer->begin(), pioneer->end(), [](const auto& b) { return b.name == "PR1"; });
  ASSERT_NE(stored_pr1, pioneer->end());
  EXPECT_EQ(stored_pr1->params, pr1->params);

  Result<int> again = store().SeedPlatforms(seeds);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, 0);
  Reopen();
  again = store().SeedPlatforms(seeds);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(*again, 0);
  EXPECT_EQ(store().ListBehaviours("pioneer3dx")->size(), 12u);
  EXPECT_EQ(store().ListBehaviours("spherobolt")->size(), 12u);
  EXPECT_EQ(store().ListPlatforms()->size(), 2u);
}

TEST_F(StoreTest, SeedingIsAllOrNothing) {
  std::vector<SeedPlatform> seeds = BundledSeeds();
  seeds[1].presets.back().intent = "maybe";  // the last behaviour of the second platform is bad
  Result<int> created = store().SeedPlatforms(seeds);
  ASSERT_FALSE(created.ok());
  EXPECT_EQ(created.status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(created.status().message(), HasSubstr("seed platform 'spherobolt'"));
  EXPECT_THAT(created.status().message(), HasSubstr("intent 'maybe'"));
  EXPECT_TRUE(store().ListPlatforms()->empty());  // the first platform was rolled back too

  seeds = BundledSeeds();
  seeds[0].presets[0].platform = "spherobolt";
  EXPECT_THAT(store().SeedPlatforms(seeds).status().message(), HasSubstr("belongs to platform 'spherobolt'"));
  EXPECT_TRUE(store().ListPlatforms()->empty());
}

TEST_F(StoreTest, SeedingLeavesAnExistingPlatformAlone) {
  ASSERT_TRUE(store().CreatePlatform({"pioneer3dx", R"({"mine": true})", "[]", 0}).ok());
  Result<int> created = store().SeedPlatforms(BundledSeeds());
  ASSERT_TRUE(created.ok());
  EXPECT_EQ(*created, 1);
  EXPECT_EQ(store().GetPlatform("pioneer3dx")->description_json, R"({"mine": true})");
  EXPECT_TRUE(store().ListBehaviours("pioneer3dx")->empty());
  EXPECT_EQ(store().ListBehaviours("spherobolt")->size(), 12u);
}

TEST_F(StoreTest, ArtefactsAreReplacedOnlyWhenTheirHashChanges) {
  Result<bool> first = store().PutArtefact({"knowledge_base", "h1", R"({"rules": 73})", 0});
  ASSERT_TRUE(first.ok()) << first.status().message();
  EXPECT_TRUE(*first);
  const std::int64_t loaded = now_ms_.load();

  now_ms_ += 1000;
  Result<bool> same = store().PutArtefact({"knowledge_base", "h1", "ignored", 0});
  ASSERT_TRUE(same.ok());
  EXPECT_FALSE(*same);
  Result<ArtefactRecord> kept = store().GetArtefact("knowledge_base");
  ASSERT_TRUE(kept.ok());
  EXPECT_EQ(kept->content, R"({"rules": 73})");
  EXPECT_EQ(kept->loaded_at_ms, loaded);

  Result<bool> changed = store().PutArtefact({"knowledge_base", "h2", R"({"rules": 70})", 0});
  ASSERT_TRUE(changed.ok());
  EXPECT_TRUE(*changed);
  Result<ArtefactRecord> replaced = store().GetArtefact("knowledge_base");
  ASSERT_TRUE(replaced.ok());
  EXPECT_EQ(replaced->hash, "h2");
  EXPECT_EQ(replaced->content, R"({"rules": 70})");
  EXPECT_EQ(replaced->loaded_at_ms, loaded + 1000);

  EXPECT_EQ(store().GetArtefact("policy").status().code(), Status::Code::kNotFound);
  EXPECT_THAT(store().PutArtefact({"policy", "", "{}", 0}).status().message(), HasSubstr("artefact hash"));
}

TEST_F(StoreTest, EverythingPersistsAcrossAReopen) {
  CreatePlatform("pioneer3dx");
  Result<BehaviourRecord> behaviour =
      store().AddBehaviour({0, "pioneer3dx", "PR1", "preset", "random", TestParams(), 0});
  ASSERT_TRUE(behaviour.ok());
  TelemetryWindow window = TestWindow("pioneer3dx", "gw-1", 7);
  window.behaviour_id = behaviour->id;
  window.label = "random";
  ASSERT_TRUE(store().InsertWindow(window).ok());
  Result<JobRecord> job = store().CreateJob({"", "grow", "pioneer3dx", "{}"});
  ASSERT_TRUE(job.ok());
  ASSERT_TRUE(store().UpdateJob(job->id, {"succeeded", 1.0, "done", R"({"versions": 1})"}).ok());
  LibraryVersionRecord version = TestVersion("pioneer3dx", "first");
  version.job_id = job->id;
  ASSERT_TRUE(store().AddLibraryVersionAndActivate(version).ok());
  ASSERT_TRUE(store().AppendGrowth({0, "pioneer3dx", 1, 1, 6, 2, R"({"accuracy": 0.9})", 0}).ok());
  ASSERT_TRUE(store().PutArtefact({"policy", "p1", "{}", 0}).ok());

  Reopen();

  EXPECT_TRUE(store().GetPlatform("pioneer3dx").ok());
  Result<BehaviourRecord> reread = store().GetBehaviour(behaviour->id);
  ASSERT_TRUE(reread.ok());
  EXPECT_EQ(reread->params, TestParams());
  Result<std::vector<TelemetryWindow>> windows = store().ListWindows("pioneer3dx");
  ASSERT_TRUE(windows.ok());
  ASSERT_EQ(windows->size(), 1u);
  EXPECT_EQ((*windows)[0].frames_blob, window.frames_blob);
  EXPECT_EQ((*windows)[0].behaviour_id, behaviour->id);
  EXPECT_EQ((*windows)[0].label, "random");
  EXPECT_EQ(*store().LastSequence("gw-1"), 7);
  Result<JobRecord> job_after = store().GetJob(job->id);
  ASSERT_TRUE(job_after.ok());
  EXPECT_EQ(job_after->state, "succeeded");  // finished jobs are not touched by recovery
  EXPECT_EQ(job_after->result_json, R"({"versions": 1})");
  Result<LibraryVersionRecord> version_after = store().GetLibraryVersion("pioneer3dx", 1);
  ASSERT_TRUE(version_after.ok());
  EXPECT_EQ(version_after->note, "first");
  EXPECT_EQ(version_after->job_id, job->id);
  EXPECT_EQ(version_after->library_json, version.library_json);
  EXPECT_EQ(*store().ActiveVersion("pioneer3dx"), 1);
  EXPECT_EQ(store().ListGrowth("pioneer3dx")->size(), 1u);
  EXPECT_EQ(store().GetArtefact("policy")->hash, "p1");
}

}  // namespace
}  // namespace comot
