// PlatformDescription ↔ JSON: exact round trips, every rejection naming its field, and the bundled
// data/platforms.json describing the simulated Sphero swarm exactly.
#include "engine/platform/platform_json.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>

#include "data/bundled_data.h"
#include "robot_gateways/sphero/sphero_swarm.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

// Parses a description after `edit` changed its JSON, expecting a rejection.
Status RejectionOf(const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json value = nlohmann::json::parse(PlatformToJsonText(SpheroPlatform()));
  edit(value);
  Result<PlatformDescription> parsed = PlatformFromJson(value);
  EXPECT_FALSE(parsed.ok());
  return parsed.status();
}

TEST(PlatformJson, RoundTripsExactly) {
  PlatformDescription odd = SpheroPlatform();
  odd.arena_width = 0.1 + 0.2;  // not representable in a short decimal
  odd.bounds[static_cast<int>(Param::kRa)] = {1.0 / 3.0, 2.0 / 3.0};
  const std::string text = PlatformToJsonText(odd);
  Result<PlatformDescription> parsed = PlatformFromJsonText(text);
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  EXPECT_EQ(parsed->arena_width, odd.arena_width);
  EXPECT_EQ(parsed->bounds[static_cast<int>(Param::kRa)].min, 1.0 / 3.0);
  EXPECT_EQ(PlatformToJsonText(*parsed), text);
}

TEST(PlatformJson, PhysicsAndCriteriaAreOptionalButCheckedWhenGiven) {
  nlohmann::json bare = nlohmann::json::parse(PlatformToJsonText(SpheroPlatform()));
  ASSERT_TRUE(bare.contains("physics") && bare.contains("collective"));
  bare.erase("physics");
  bare.erase("collective");
  Result<PlatformDescription> parsed = PlatformFromJson(bare);
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  EXPECT_FALSE(parsed->collective.described());
  EXPECT_EQ(parsed->physics.body_length, 0.0);
  EXPECT_FALSE(PlatformToJson(*parsed).contains("collective"));

  EXPECT_THAT(RejectionOf([](nlohmann::json& j) { j["physics"].erase("max_deceleration"); }).message(),
              HasSubstr("physics.max_deceleration is missing"));
  EXPECT_THAT(RejectionOf([](nlohmann::json& j) { j["physics"]["body_length"] = -1; }).message(),
              HasSubstr("physics.body_length must be finite and not negative"));
  EXPECT_THAT(RejectionOf([](nlohmann::json& j) { j["physics"]["body_length"] = 0; }).message(),
              HasSubstr("collective criteria need physics.body_length"));
  EXPECT_THAT(RejectionOf([](nlohmann::json& j) { j["collective"]["min_group_share"] = 1.5; }).message(),
              HasSubstr("collective.min_group_share must be within [0, 1], got 1.5"));
  EXPECT_THAT(RejectionOf([](nlohmann::json& j) { j["collective"] = 3; }).message(),
              HasSubstr("collective must be an object"));
}

TEST(PlatformJson, BoundsAreKeyedByParameterNameInAnyCase) {
  Result<PlatformDescription> parsed = PlatformFromJson(nlohmann::json::parse(R"({
    "name": "tiny", "agent_count": 2, "arena": {"width": 1, "height": 2}, "tick_seconds": 0.5,
    "units": {"length": "m", "speed": "m/s"},
    "bounds": {"pa": {"min": 0, "max": 1}, "PC": {"min": 0, "max": 1}, "Ps": {"min": 0, "max": 1},
               "ra": {"min": 1, "max": 9}, "rc": {"min": 1, "max": 8}, "rs": {"min": 1, "max": 7},
               "vmin": {"min": 0, "max": 1}, "vmax": {"min": 0.5, "max": 1}, "wc": {"min": 0, "max": 3},
               "wa": {"min": 0, "max": 2}, "ws": {"min": 0, "max": 1}}})"));
  ASSERT_TRUE(parsed.ok()) << parsed.status().message();
  EXPECT_EQ(parsed->bound(Param::kRa).max, 9);
  EXPECT_EQ(parsed->bound(Param::kWc).max, 3);
  EXPECT_EQ(parsed->bound(Param::kVmax).min, 0.5);
  EXPECT_EQ(parsed->agent_count, 2);
  EXPECT_EQ(parsed->arena_height, 2);
}

TEST(PlatformJson, RejectionsNameTheField) {
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    std::function<void(nlohmann::json&)> edit;
    std::string field;
  };
  const std::vector<Case> cases = {
      {[](nlohmann::json& j) { j["name"] = "Sphero Bolt"; }, "name 'Sphero Bolt'"},
      {[](nlohmann::json& j) { j["name"] = ""; }, "name ''"},
      {[](nlohmann::json& j) { j["name"] = std::string(65, 'a'); }, "must be 1-64 characters"},
      {[](nlohmann::json& j) { j.erase("name"); }, "name is missing"},
      {[](nlohmann::json& j) { j["agent_count"] = 0; }, "agent_count must be at least 1"},
      {[](nlohmann::json& j) { j["agent_count"] = 2.5; }, "agent_count must be an integer"},
      {[](nlohmann::json& j) { j["arena"]["width"] = -1; }, "arena.width must be positive"},
      {[](nlohmann::json& j) { j["arena"].erase("height"); }, "arena.height is missing"},
      {[](nlohmann::json& j) { j["tick_seconds"] = "fast"; }, "tick_seconds must be a number"},
      {[](nlohmann::json& j) { j["units"]["speed"] = ""; }, "units.speed must not be empty"},
      {[](nlohmann::json& j) {
         j["bounds"]["Rs"] = {{"min", 9}, {"max", 5}};
       },
       "bounds.Rs: min 9 exceeds max 5"},
      {[inf](nlohmann::json& j) { j["bounds"]["Vmax"]["max"] = inf; }, "bounds.Vmax.max"},
      {[](nlohmann::json& j) { j["bounds"].erase("Pc"); }, "bounds.Pc is missing"},
      {[](nlohmann::json& j) {
         j["bounds"]["ws"] = {{"min", 0}, {"max", 1}};
       },
       "bounds.Ws is given twice"},
      {[](nlohmann::json& j) {
         j["bounds"]["Speed"] = {{"min", 0}, {"max", 1}};
       },
       "bounds.Speed is not one of"},
      {[](nlohmann::json& j) { j["bounds"]["Ra"].erase("min"); }, "bounds.Ra.min is missing"},
  };
  for (const Case& c : cases) {
    const Status s = RejectionOf(c.edit);
    EXPECT_EQ(s.code(), Status::Code::kInvalidArgument) << c.field;
    EXPECT_THAT(s.message(), HasSubstr(c.field));
  }
}

TEST(PlatformJson, TheStructIsValidatedToo) {
  PlatformDescription p = SpheroPlatform();
  p.bounds[static_cast<int>(Param::kPs)].min = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(ValidatePlatformDescription(p).message(), HasSubstr("bounds.Ps.min is not a finite number"));
  p = SpheroPlatform();
  p.tick_seconds = -0.25;
  EXPECT_THAT(ValidatePlatformDescription(p).message(), HasSubstr("tick_seconds"));
  EXPECT_TRUE(ValidatePlatformDescription(SpheroPlatform()).ok());
  EXPECT_TRUE(ValidatePlatformDescription(BoidPlatform()).ok());
}

TEST(PlatformJson, AFileNamesTheEntryAndRejectsDuplicates) {
  const std::string sphero = PlatformToJsonText(SpheroPlatform());
  EXPECT_THAT(ParsePlatforms("[]").status().message(), HasSubstr("'platforms' array"));
  EXPECT_THAT(ParsePlatforms(R"({"platforms": [)" + sphero + R"(, {"name": "x"}]})").status().message(),
              HasSubstr("platforms[1].agent_count is missing"));
  EXPECT_THAT(ParsePlatforms(R"({"platforms": [)" + sphero + ", " + sphero + "]}").status().message(),
              HasSubstr("platforms[1].name 'spherobolt' is given twice"));
}

TEST(PlatformJson, TheBundledFileDescribesTheSpheroSimulationExactly) {
  Result<std::vector<PlatformDescription>> bundled = ParsePlatforms(embedded::PlatformsJson());
  ASSERT_TRUE(bundled.ok()) << bundled.status().message();
  ASSERT_EQ(bundled->size(), 2u);
  EXPECT_EQ((*bundled)[0].name, "pioneer3dx");  // checked against PioneerPlatform() in pioneer_sim_test
  EXPECT_EQ(PlatformToJsonText((*bundled)[1]), PlatformToJsonText(SpheroPlatform()));
}

TEST(PlatformJson, ParamsAreWrittenByNameInThePapersOrder) {
  SwarmParams params;
  for (int i = 0; i < kParamCount; ++i) params.values[i] = i + 0.5;
  EXPECT_EQ(
      SwarmParamsToJson(params).dump(),
      R"({"Ws":0.5,"Wa":1.5,"Wc":2.5,"Vmax":3.5,"Vmin":4.5,"Rs":5.5,"Rc":6.5,"Ra":7.5,"Ps":8.5,"Pc":9.5,"Pa":10.5})");
}

}  // namespace
}  // namespace comot
