// PlatformCatalog: first-start seeding (once), creating platforms with validation, and what a
// platform reports about its data.
#include "server/core/platform_catalog.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/platform/platform_json.h"
#include "server/core/core_test_support.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

TEST_F(CoreTest, FirstStartSeedsTheRobotPlatformsWithThePresetsOnlyOnce) {
  Result<std::vector<PlatformInfo>> platforms = core().platforms().ListPlatforms();
  ASSERT_TRUE(platforms.ok()) << platforms.status().message();
  ASSERT_EQ(platforms->size(), 2u);
  EXPECT_EQ((*platforms)[0].description.name, "pioneer3dx");
  EXPECT_EQ(PlatformToJsonText((*platforms)[1].description), PlatformToJsonText(SpheroPlatform()));
  for (const PlatformInfo& p : *platforms) {
    EXPECT_EQ(p.behaviours.random, 6) << p.description.name;
    EXPECT_EQ(p.behaviours.collective, 6) << p.description.name;
    EXPECT_EQ(p.behaviours.unlabelled, 0) << p.description.name;
    EXPECT_EQ(p.window_count, 0);
    EXPECT_FALSE(p.active_version.has_value());
  }
  const BehaviourRecord sr1 = Behaviour(kSphero, "SR1");
  EXPECT_EQ(sr1.origin, "preset");
  EXPECT_EQ(sr1.label, "random");
  EXPECT_EQ(store().GetArtefact(kPolicyFile)->content, BundledArtefacts().TextOf(kPolicyFile));
  EXPECT_TRUE(ParsePresets(store().GetPlatform(kSphero)->presets_json).ok());

  // A later start neither re-creates the presets nor touches what was added since.
  ASSERT_TRUE(store().AddBehaviour({0, std::string(kSphero), "extra", "telemetry", "unlabelled", sr1.params, 0}).ok());
  Restart();
  Result<PlatformInfo> sphero = core().platforms().GetPlatform(kSphero);
  ASSERT_TRUE(sphero.ok());
  EXPECT_EQ(sphero->behaviours.random, 6);
  EXPECT_EQ(sphero->behaviours.unlabelled, 1);
  EXPECT_EQ(*core().platforms().SeedBundledPlatforms(), 0);
}

TEST_F(CoreTest, CreatedPlatformsAreValidatedAndUnique) {
  PlatformDescription roomba = SpheroPlatform();
  roomba.name = "roomba";
  roomba.agent_count = 5;
  Result<PlatformInfo> created = core().platforms().CreatePlatform(roomba);
  ASSERT_TRUE(created.ok()) << created.status().message();
  EXPECT_EQ(PlatformToJsonText(created->description), PlatformToJsonText(roomba));
  EXPECT_EQ(created->behaviours.random + created->behaviours.collective + created->behaviours.unlabelled, 0);
  EXPECT_EQ(PlatformToJsonText(*core().platforms().Description("roomba")), PlatformToJsonText(roomba));

  EXPECT_EQ(core().platforms().CreatePlatform(roomba).status().code(), Status::Code::kAlreadyExists);

  const auto rejection = [&](const std::function<void(PlatformDescription&)>& edit) {
    PlatformDescription bad = roomba;
    bad.name = "roomba2";
    edit(bad);
    const Status s = core().platforms().CreatePlatform(bad).status();
    EXPECT_EQ(s.code(), Status::Code::kInvalidArgument);
    return s.message();
  };
  EXPECT_THAT(rejection([](auto& d) { d.name = "Roomba 2"; }), HasSubstr("description: name 'Roomba 2'"));
  EXPECT_THAT(rejection([](auto& d) {
                d.bounds[static_cast<int>(Param::kRc)] = {50, 10};
              }),
              HasSubstr("description: bounds.Rc: min 50 exceeds max 10"));
  EXPECT_THAT(rejection([](auto& d) { d.arena_width = std::nan(""); }), HasSubstr("arena.width"));
  EXPECT_THAT(rejection([](auto& d) { d.agent_count = 0; }), HasSubstr("agent_count must be at least 1"));
  EXPECT_THAT(rejection([](auto& d) { d.agent_count = 65; }), HasSubstr("exceeds the 64 robots"));
  EXPECT_THAT(rejection([](auto& d) { d.tick_seconds = 0; }), HasSubstr("tick_seconds must be positive"));
  EXPECT_EQ(core().platforms().GetPlatform("roomba2").status().code(), Status::Code::kNotFound);
  EXPECT_EQ(core().platforms().ListPlatforms()->size(), 3u);
}

TEST_F(CoreTest, APlatformCountsItsWindowsAndBehaviours) {
  IngestPresetWindows("random");
  Result<PlatformInfo> sphero = core().platforms().GetPlatform(kSphero);
  ASSERT_TRUE(sphero.ok());
  EXPECT_EQ(sphero->window_count, 6);
  Result<std::vector<BehaviourRecord>> behaviours = core().platforms().ListBehaviours(kSphero);
  ASSERT_TRUE(behaviours.ok());
  for (const BehaviourRecord& b : *behaviours) {
    EXPECT_EQ(b.window_count, b.label == "random" ? 1 : 0) << b.name;
  }
  EXPECT_EQ(core().platforms().GetPlatform("nowhere").status().code(), Status::Code::kNotFound);
  EXPECT_EQ(core().platforms().ListBehaviours("nowhere").status().code(), Status::Code::kNotFound);
}

}  // namespace
}  // namespace comot
