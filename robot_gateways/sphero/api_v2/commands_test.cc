// The command builders produce the Python client's bytes (docs/sphero-api-v2.md, "Test vectors"),
// survive the codec for every sequence number, and their replies parse into values or Statuses.
#include "robot_gateways/sphero/api_v2/commands.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

#include "engine/common/status_test_util.h"

namespace comot::sphero {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

Packet ResponseTo(const Packet& command, ErrorCode error, std::vector<uint8_t> payload = {}) {
  Packet response;
  response.flags = kIsResponse;
  response.device_id = command.device_id;
  response.command_id = command.command_id;
  response.sequence = command.sequence;
  response.error_code = error;
  response.payload = std::move(payload);
  return response;
}

TEST(SpheroCommands, WakeMatchesThePythonClientsBytes) {
  EXPECT_THAT(Encode(Wake(0)), ElementsAre(0x8D, 0x0A, 0x13, 0x0D, 0x00, 0xD5, 0xD8));
}

TEST(SpheroCommands, WakeWithSequence0x8DMatchesThePythonClientsEscapedBytes) {
  EXPECT_THAT(Encode(Wake(0x8D)), ElementsAre(0x8D, 0x0A, 0x13, 0x0D, 0xAB, 0x05, 0x48, 0xD8));
}

TEST(SpheroCommands, DriveWithHeadingMatchesThePythonClientsBytes) {
  EXPECT_THAT(Encode(DriveWithHeading(1, 100, 90, 0)),
              ElementsAre(0x8D, 0x3A, 0x12, 0x01, 0x16, 0x07, 0x01, 0x64, 0x00, 0x5A, 0x00, 0xD6, 0xD8));
}

TEST(SpheroCommands, ResetLocatorMatchesThePythonClientsBytes) {
  EXPECT_THAT(Encode(ResetLocator(3)), ElementsAre(0x8D, 0x3A, 0x12, 0x01, 0x18, 0x13, 0x03, 0x84, 0xD8));
}

TEST(SpheroCommands, SetSensorStreamingMaskMatchesThePythonClientsBytes) {
  EXPECT_THAT(Encode(SetSensorStreamingMask(5, 100, 0, 0x00010078)),
              ElementsAre(0x8D, 0x3A, 0x12, 0x01, 0x18, 0x00, 0x05, 0x00, 0x64, 0x00, 0x00, 0x01, 0x00, 0x78, 0xB8,
                          0xD8));
}

TEST(SpheroCommands, FlagsAre0x3AWithTargetAndSource0x1AWithTargetOnlyAnd0x0AWithNeither) {
  EXPECT_EQ(DriveWithHeading(0, 0, 0, 0).flags, 0x3A);
  EXPECT_EQ(DriveWithHeading(0, 0, 0, 0, Addressing::TargetOnly()).flags, 0x1A);
  EXPECT_EQ(DriveWithHeading(0, 0, 0, 0, Addressing::None()).flags, 0x0A);
  EXPECT_EQ(Wake(0).flags, 0x0A);
  const Packet js_style = ResetYaw(2, Addressing::TargetOnly());
  EXPECT_EQ(js_style.target_id, kBoltSecondaryProcessor);
  EXPECT_FALSE(js_style.source_id.has_value());
}

TEST(SpheroCommands, PowerCommandsGoUnaddressedAndDriveAndSensorCommandsToTheSecondaryProcessor) {
  for (const Packet& power : {Wake(0), Sleep(0), GetBatteryVoltage(0)}) {
    EXPECT_EQ(power.device_id, kDevicePower);
    EXPECT_FALSE(power.target_id.has_value());
    EXPECT_FALSE(power.source_id.has_value());
  }
  for (const Packet& targeted : {DriveWithHeading(0, 0, 0, 0), RawMotors(0, MotorMode::kOff, 0, MotorMode::kOff, 0),
                                 ResetYaw(0), ResetLocator(0), SetLocatorFlags(0, 1),
                                 SetSensorStreamingMask(0, 0, 0, 0), SetExtendedSensorStreamingMask(0, 0)}) {
    EXPECT_EQ(targeted.target_id, 0x12);
    EXPECT_EQ(targeted.source_id, 0x01);
  }
}

TEST(SpheroCommands, EachCommandHasItsDocumentedDeviceCommandAndPayload) {
  EXPECT_EQ(Sleep(0).command_id, 0x01);
  EXPECT_EQ(GetBatteryVoltage(0).command_id, 0x03);
  EXPECT_EQ(Wake(0).command_id, 0x0D);

  const Packet motors = RawMotors(0, MotorMode::kForward, 200, MotorMode::kReverse, 50);
  EXPECT_EQ(motors.device_id, 0x16);
  EXPECT_EQ(motors.command_id, 0x01);
  EXPECT_THAT(motors.payload, ElementsAre(1, 200, 2, 50));

  const Packet yaw = ResetYaw(0);
  EXPECT_EQ(yaw.device_id, 0x16);
  EXPECT_EQ(yaw.command_id, 0x06);
  EXPECT_TRUE(yaw.payload.empty());

  const Packet locator_flags = SetLocatorFlags(0, 0x01);
  EXPECT_EQ(locator_flags.device_id, 0x18);
  EXPECT_EQ(locator_flags.command_id, 0x17);
  EXPECT_THAT(locator_flags.payload, ElementsAre(0x01));

  const Packet extended = SetExtendedSensorStreamingMask(0, 0x12345678);
  EXPECT_EQ(extended.device_id, 0x18);
  EXPECT_EQ(extended.command_id, 0x0C);
  EXPECT_THAT(extended.payload, ElementsAre(0x12, 0x34, 0x56, 0x78));

  EXPECT_THAT(DriveWithHeading(0, 255, 359, kDriveReverse | kDriveBoost).payload, ElementsAre(255, 0x01, 0x67, 0x03));
}

TEST(SpheroCommands, DriveWithHeadingTakesHeadingsModulo360) {
  EXPECT_EQ(DriveWithHeading(0, 10, 360, 0).payload, DriveWithHeading(0, 10, 0, 0).payload);
  EXPECT_EQ(DriveWithHeading(0, 10, 450, 0).payload, DriveWithHeading(0, 10, 90, 0).payload);
}

TEST(SpheroCommands, EveryCommandRoundTripsThroughTheCodecForEverySequence) {
  const std::vector<std::function<Packet(uint8_t, Addressing)>> builders = {
      [](uint8_t s, Addressing a) { return Wake(s, a); },
      [](uint8_t s, Addressing a) { return Sleep(s, a); },
      [](uint8_t s, Addressing a) { return GetBatteryVoltage(s, a); },
      [](uint8_t s, Addressing a) { return DriveWithHeading(s, s, static_cast<uint16_t>(s * 7), s & 0x3F, a); },
      [](uint8_t s, Addressing a) {
        return RawMotors(s, MotorMode::kForward, s, MotorMode::kReverse, static_cast<uint8_t>(255 - s), a);
      },
      [](uint8_t s, Addressing a) { return ResetYaw(s, a); },
      [](uint8_t s, Addressing a) { return ResetLocator(s, a); },
      [](uint8_t s, Addressing a) { return SetLocatorFlags(s, s, a); },
      [](uint8_t s, Addressing a) {
        return SetSensorStreamingMask(s, static_cast<uint16_t>(s * 257), s, 0x00010078u * s, a);
      },
      [](uint8_t s, Addressing a) { return SetExtendedSensorStreamingMask(s, 0x8DD8AB00u | s, a); },
  };
  const std::vector<Addressing> addressings = {Addressing::None(), Addressing::TargetOnly(),
                                               Addressing::TargetAndSource(), Addressing::TargetAndSource(0xAB, 0x8D)};
  int escaped_frames = 0;
  for (const auto& build : builders) {
    for (const Addressing& addressing : addressings) {
      for (int sequence = 0; sequence <= 254; ++sequence) {
        const Packet command = build(static_cast<uint8_t>(sequence), addressing);
        const std::vector<uint8_t> frame = Encode(command);
        if (std::find(frame.begin(), frame.end(), kEscape) != frame.end()) ++escaped_frames;
        Result<Packet> decoded = Decode(frame);
        COMOT_ASSERT_OK(decoded) << HexBytes(frame);
        ASSERT_EQ(*decoded, command) << HexBytes(frame);
      }
    }
  }
  EXPECT_GT(escaped_frames, 1000);  // the loop did exercise escaping, in headers, payloads and CHK
}

TEST(SpheroCommands, SequenceNumbersWrapAfter254Because255MarksAsyncMessages) {
  EXPECT_EQ(NextSequence(0), 1);
  EXPECT_EQ(NextSequence(253), 254);
  EXPECT_EQ(NextSequence(254), 0);
  EXPECT_EQ(NextSequence(255), 0);
}

TEST(SpheroCommands, BatteryVoltageIsHundredthsOfAVolt) {
  const Packet request = GetBatteryVoltage(9);
  Result<double> volts = ParseBatteryVoltage(ResponseTo(request, ErrorCode::kSuccess, {0x01, 0x6F}));
  COMOT_ASSERT_OK(volts);
  EXPECT_DOUBLE_EQ(*volts, 3.67);
}

TEST(SpheroCommands, BatteryVoltageRejectsOtherRepliesErrorsAndWrongLengths) {
  Result<double> other = ParseBatteryVoltage(ResponseTo(Wake(1), ErrorCode::kSuccess, {0x01, 0x6F}));
  EXPECT_EQ(other.status().code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(other.status().message(), HasSubstr("got wake"));

  Result<double> busy = ParseBatteryVoltage(ResponseTo(GetBatteryVoltage(1), ErrorCode::kBusy));
  EXPECT_EQ(busy.status().code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(busy.status().message(), HasSubstr("get battery voltage"));
  EXPECT_THAT(busy.status().message(), HasSubstr("busy"));

  Result<double> short_reply = ParseBatteryVoltage(ResponseTo(GetBatteryVoltage(1), ErrorCode::kSuccess, {0x01}));
  EXPECT_THAT(short_reply.status().message(), HasSubstr("expected 2 payload bytes, got 1"));
}

TEST(SpheroCommands, AnErrorResponseBecomesAStatusNamingTheCommandAndTheError) {
  const Status status = ResponseStatus(ResponseTo(DriveWithHeading(1, 100, 90, 0), ErrorCode::kBadParameterValue));
  EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
  EXPECT_EQ(status.message(),
            "sphero drive with heading (DID 0x16 CID 0x07, seq 1) failed: bad parameter value (error 7)");

  const Status unknown_command = ResponseStatus([] {
    Packet response;
    response.flags = kIsResponse;
    response.device_id = 0x1A;
    response.command_id = 0x04;
    response.sequence = 2;
    response.error_code = ErrorCode::kTargetUnavailable;
    return response;
  }());
  EXPECT_EQ(unknown_command.code(), Status::Code::kFailedPrecondition);
  EXPECT_EQ(unknown_command.message(), "sphero DID 0x1A CID 0x04, seq 2 failed: target unavailable (error 10)");

  const Status failed = ResponseStatus(ResponseTo(ResetLocator(3), ErrorCode::kFailed));
  EXPECT_EQ(failed.code(), Status::Code::kInternal);
  EXPECT_THAT(failed.message(), HasSubstr("reset locator"));

  const Status beyond = ResponseStatus(ResponseTo(ResetLocator(3), static_cast<ErrorCode>(42)));
  EXPECT_EQ(beyond.code(), Status::Code::kInternal);
  EXPECT_THAT(beyond.message(), HasSubstr("unknown error code (error 42)"));
}

TEST(SpheroCommands, ASuccessfulResponseIsOkAndACommandIsNoResponse) {
  COMOT_EXPECT_OK(ResponseStatus(ResponseTo(Wake(0), ErrorCode::kSuccess)));
  const Status not_a_response = ResponseStatus(Wake(0));
  EXPECT_EQ(not_a_response.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(not_a_response.message(), HasSubstr("is not a response"));
}

TEST(SpheroCommands, AResponseAnswersTheCommandWhoseDidCidAndSeqItEchoes) {
  const Packet drive = DriveWithHeading(4, 100, 90, 0);
  EXPECT_TRUE(IsResponseTo(ResponseTo(drive, ErrorCode::kSuccess), drive));
  EXPECT_FALSE(IsResponseTo(ResponseTo(DriveWithHeading(5, 100, 90, 0), ErrorCode::kSuccess), drive));
  EXPECT_FALSE(IsResponseTo(ResponseTo(ResetYaw(4), ErrorCode::kSuccess), drive));
  EXPECT_FALSE(IsResponseTo(drive, drive));
}

TEST(SpheroCommands, CommandsAreNamedOrShownByDidAndCid) {
  EXPECT_EQ(CommandName(kDeviceSensor, kSensorSetStreamingMask), "set sensor streaming mask");
  EXPECT_EQ(CommandName(kDeviceIo, 0x04), "DID 0x1A CID 0x04");
}

}  // namespace
}  // namespace comot::sphero
