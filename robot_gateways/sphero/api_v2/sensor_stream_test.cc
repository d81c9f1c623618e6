// Sensor-stream payloads decode into the quantities their masks select, in the robot's order
// (docs/sphero-api-v2.md, "Sensor streaming"), and mismatched lengths are refused.
#include "robot_gateways/sphero/api_v2/sensor_stream.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <vector>

#include "engine/common/status_test_util.h"
#include "robot_gateways/sphero/api_v2/commands.h"

namespace comot::sphero {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

// An async streaming packet as a BOLT sends it, carrying `values`.
Packet StreamPacket(const std::vector<float>& values) {
  Packet packet;
  packet.flags = kHasTargetId | kHasSourceId;
  packet.target_id = kClientSourceId;
  packet.source_id = kBoltSecondaryProcessor;
  packet.device_id = kDeviceSensor;
  packet.command_id = kSensorStreamingData;
  packet.sequence = kAsyncSequence;
  for (float value : values) AppendFloat32(packet.payload, value);
  return packet;
}

TEST(SpheroSensorStream, ThePoseMaskCarriesYawXYVxVyInThatOrder) {
  EXPECT_EQ(kSensorMaskPose, 0x00010078u);
  Result<SensorSample> sample = DecodeSensorStream(StreamPacket({90.5f, 1.25f, -0.5f, 0.125f, -2.0f}), 0x00010078, 0);
  COMOT_ASSERT_OK(sample);
  EXPECT_EQ(sample->yaw, 90.5);
  EXPECT_EQ(sample->locator_x, 1.25);
  EXPECT_EQ(sample->locator_y, -0.5);
  EXPECT_EQ(sample->velocity_x, 0.125);
  EXPECT_EQ(sample->velocity_y, -2.0);
  EXPECT_FALSE(sample->pitch.has_value());
  EXPECT_FALSE(sample->roll.has_value());
  EXPECT_FALSE(sample->accel_x.has_value());
  EXPECT_THAT(sample->values, ElementsAre(90.5f, 1.25f, -0.5f, 0.125f, -2.0f));
}

TEST(SpheroSensorStream, ValuesAreAssignedHighestBitFirst) {
  const uint32_t mask = kSensorMaskPitch | kSensorMaskRoll | kSensorMaskYaw | kSensorMaskAccelerometerX |
                        kSensorMaskAccelerometerY | kSensorMaskAccelerometerZ | kSensorMaskLocatorX |
                        kSensorMaskLocatorY | kSensorMaskVelocityX | kSensorMaskVelocityY;
  Result<SensorSample> sample =
      DecodeSensorStream(StreamPacket({1, 2, 3, 4, 5, 6, 7, 8, 9, 10}), mask, 0);
  COMOT_ASSERT_OK(sample);
  EXPECT_EQ(sample->pitch, 1);
  EXPECT_EQ(sample->roll, 2);
  EXPECT_EQ(sample->yaw, 3);
  EXPECT_EQ(sample->accel_x, 4);
  EXPECT_EQ(sample->accel_y, 5);
  EXPECT_EQ(sample->accel_z, 6);
  EXPECT_EQ(sample->locator_x, 7);
  EXPECT_EQ(sample->locator_y, 8);
  EXPECT_EQ(sample->velocity_x, 9);
  EXPECT_EQ(sample->velocity_y, 10);
}

TEST(SpheroSensorStream, ExtendedMaskValuesFollowTheMaskValues) {
  Result<SensorSample> sample =
      DecodeSensorStream(StreamPacket({45.0f, 0.5f, 7.0f, 8.0f}), kSensorMaskYaw | kSensorMaskLocatorX, 0x06000000);
  COMOT_ASSERT_OK(sample);
  EXPECT_EQ(sample->yaw, 45.0);
  EXPECT_EQ(sample->locator_x, 0.5);
  EXPECT_THAT(sample->values, ElementsAre(45.0f, 0.5f, 7.0f, 8.0f));
}

TEST(SpheroSensorStream, BitsWithoutANamedFieldStillTakeTheirValue) {
  // 0x80 sits between yaw and locator x on the wire.
  Result<SensorSample> sample =
      DecodeSensorStream(StreamPacket({10.0f, 99.0f, 2.0f}), kSensorMaskYaw | 0x80 | kSensorMaskLocatorX, 0);
  COMOT_ASSERT_OK(sample);
  EXPECT_EQ(sample->yaw, 10.0);
  EXPECT_EQ(sample->locator_x, 2.0);
  EXPECT_THAT(sample->values, ElementsAre(10.0f, 99.0f, 2.0f));
}

TEST(SpheroSensorStream, APayloadOfTheWrongLengthIsRejectedWithExpectedAndReceivedBytes) {
  Result<SensorSample> sample = DecodeSensorStream(StreamPacket({1, 2, 3, 4}), 0x00010078, 0);
  ASSERT_FALSE(sample.ok());
  EXPECT_EQ(sample.status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(sample.status().message(), HasSubstr("expected 20 payload bytes"));
  EXPECT_THAT(sample.status().message(), HasSubstr("mask 0x00010078"));
  EXPECT_THAT(sample.status().message(), HasSubstr("got 16"));

  Packet ragged = StreamPacket({1, 2, 3, 4, 5});
  ragged.payload.pop_back();
  EXPECT_THAT(DecodeSensorStream(ragged, 0x00010078, 0).status().message(), HasSubstr("got 19"));
}

TEST(SpheroSensorStream, AnotherCommandIsNotASensorStream) {
  Packet response = StreamPacket({});
  response.command_id = kSensorResetLocator;
  Result<SensorSample> sample = DecodeSensorStream(response, 0, 0);
  EXPECT_EQ(sample.status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(sample.status().message(), HasSubstr("expected DID 0x18 CID 0x02, got DID 0x18 CID 0x13"));
}

TEST(SpheroSensorStream, AStreamedFrameDecodesAfterTheCodec) {
  const std::vector<float> values = {std::bit_cast<float>(0x3FAB8DD8u), 3.14159f, -0.0f, 123456.0f, 1.0f / 3.0f};
  const std::vector<uint8_t> frame = Encode(StreamPacket(values));
  ASSERT_NE(std::find(frame.begin(), frame.end(), kEscape), frame.end());
  Result<Packet> packet = Decode(frame);
  COMOT_ASSERT_OK(packet);
  Result<SensorSample> sample = DecodeSensorStream(*packet, kSensorMaskPose, 0);
  COMOT_ASSERT_OK(sample);
  EXPECT_EQ(sample->values, values);
  EXPECT_EQ(sample->velocity_y, 1.0f / 3.0f);
}

TEST(SpheroSensorStream, EmptyMasksExpectAnEmptyPayload) {
  Result<SensorSample> sample = DecodeSensorStream(StreamPacket({}), 0, 0);
  COMOT_ASSERT_OK(sample);
  EXPECT_TRUE(sample->values.empty());
}

TEST(SpheroSensorStream, SetBitsAreListedHighestFirst) {
  EXPECT_THAT(SetBitsHighestFirst(0x00010078), ElementsAre(0x00010000u, 0x40u, 0x20u, 0x10u, 0x08u));
  EXPECT_THAT(SetBitsHighestFirst(0x80000001), ElementsAre(0x80000000u, 0x1u));
  EXPECT_TRUE(SetBitsHighestFirst(0).empty());
}

}  // namespace
}  // namespace comot::sphero
