// The engine's types on the wire: every value survives the round trip, and what only the wire can
// get wrong — a parameter or bound left out, a count beyond int — is reported by field.
#include "contract/types_conversion.h"

#include <limits>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/platform/platform_description.h"

namespace comot::contract {
namespace {

using ::testing::HasSubstr;

SwarmParams Distinct() {
  SwarmParams p;
  for (int k = 0; k < kParamCount; ++k) p.values[k] = 0.5 + k;
  return p;
}

TEST(TypesConversion, ParamsRoundTripInThePapersOrder) {
  v1::SwarmParams wire;
  ToProto(Distinct(), &wire);
  EXPECT_EQ(wire.ws(), 0.5);
  EXPECT_EQ(wire.pa(), 10.5);
  Result<SwarmParams> back = ParamsFromProto(wire, "params");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->values, Distinct().values);
}

// proto3 reads an absent double as 0; a configuration with a parameter left out must not pass for
// one with a real zero (comotctl once read it as NaN, the server as an error: now both the latter).
TEST(TypesConversion, AParameterLeftOutIsNamed) {
  v1::SwarmParams wire;
  ToProto(Distinct(), &wire);
  wire.clear_rs();
  Result<SwarmParams> back = ParamsFromProto(wire, "run_job.params");
  ASSERT_FALSE(back.ok());
  EXPECT_EQ(back.status().code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(back.status().message(), "run_job.params.rs is missing");
  wire.set_rs(0.0);
  EXPECT_TRUE(ParamsFromProto(wire, "run_job.params").ok());
}

TEST(TypesConversion, DescriptionsRoundTripWithPhysicsAndCriteria) {
  PlatformDescription d = BoidPlatform();
  d.physics = {.body_length = 0.5, .speed_unit_per_second = 1.0, .max_deceleration = 2.0};
  d.collective.link_length = 4.0;
  v1::PlatformDescription wire;
  ToProto(d, &wire);
  Result<PlatformDescription> back = DescriptionFromProto(wire, "description");
  ASSERT_TRUE(back.ok()) << back.status().message();
  EXPECT_EQ(back->name, d.name);
  EXPECT_EQ(back->agent_count, d.agent_count);
  EXPECT_EQ(back->arena_width, d.arena_width);
  EXPECT_EQ(back->tick_seconds, d.tick_seconds);
  for (int k = 0; k < kParamCount; ++k) {
    EXPECT_EQ(back->bounds[k].min, d.bounds[k].min) << kParamNames[k];
    EXPECT_EQ(back->bounds[k].max, d.bounds[k].max) << kParamNames[k];
  }
  EXPECT_EQ(back->physics.max_deceleration, 2.0);
  EXPECT_EQ(back->collective.link_length, 4.0);
  EXPECT_EQ(back->collective.min_polarisation, d.collective.min_polarisation);

  wire.mutable_bounds()->clear_vmin();
  Result<PlatformDescription> missing = DescriptionFromProto(wire, "description");
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.status().message(), HasSubstr("description.bounds.vmin is missing"));
}

TEST(TypesConversion, FramesRoundTripRobotByRobot) {
  TrajectoryFrame frame;
  frame.seconds = 1.25;
  frame.swarm.x = {1, 2};
  frame.swarm.y = {3, 4};
  frame.swarm.vx = {5, 6};
  frame.swarm.vy = {7, 8};
  frame.heading = {0.1, 0.2};
  google::protobuf::RepeatedPtrField<v1::Frame> wire;
  ToProto(frame, wire.Add());
  const std::vector<TrajectoryFrame> back = FramesFromProto(wire);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].seconds, 1.25);
  EXPECT_EQ(back[0].swarm.x, frame.swarm.x);
  EXPECT_EQ(back[0].swarm.vy, frame.swarm.vy);
  EXPECT_EQ(back[0].heading, frame.heading);
}

TEST(TypesConversion, CountsSaturateAndTimestampsKeepNanosPositive) {
  EXPECT_EQ(SaturatedInt(7), 7);
  EXPECT_EQ(SaturatedInt(std::numeric_limits<std::uint32_t>::max()), std::numeric_limits<int>::max());
  google::protobuf::Timestamp t;
  SetTimestamp(-1, &t);
  EXPECT_EQ(t.seconds(), -1);
  EXPECT_EQ(t.nanos(), 999'000'000);
  SetTimestamp(1'500, &t);
  EXPECT_EQ(t.seconds(), 1);
  EXPECT_EQ(t.nanos(), 500'000'000);
}

}  // namespace
}  // namespace comot::contract
