// The API v2 frame codec against the byte vectors of docs/sphero-api-v2.md, built by hand here so
// the codec is checked independently of the command builders.
#include "robot_gateways/sphero/api_v2/packet.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "engine/common/status_test_util.h"

namespace comot::sphero {
namespace {

using ::testing::ElementsAre;
using ::testing::ElementsAreArray;
using ::testing::HasSubstr;

using Bytes = std::vector<uint8_t>;

Packet WakePacket(uint8_t sequence) {
  Packet packet;
  packet.flags = kRequestsResponse | kResetsInactivityTimeout;
  packet.device_id = 0x13;
  packet.command_id = 0x0D;
  packet.sequence = sequence;
  return packet;
}

// A frame around `body` (FLAGS … DATA, unescaped, no special bytes) with the right checksum.
Bytes FrameAround(Bytes body) {
  body.push_back(Checksum(body));
  body.insert(body.begin(), kStartOfPacket);
  body.push_back(kEndOfPacket);
  return body;
}

std::string DecodeError(const Bytes& frame) {
  Result<Packet> packet = Decode(frame);
  EXPECT_FALSE(packet.ok()) << HexBytes(frame) << " decoded";
  EXPECT_EQ(packet.status().code(), Status::Code::kInvalidArgument);
  return packet.status().message();
}

TEST(SpheroPacket, WakeMatchesThePythonClientsBytes) {
  EXPECT_THAT(Encode(WakePacket(0)), ElementsAre(0x8D, 0x0A, 0x13, 0x0D, 0x00, 0xD5, 0xD8));
}

TEST(SpheroPacket, ASequenceOf0x8DIsEscapedAndTheChecksumUsesTheUnescapedByte) {
  EXPECT_THAT(Encode(WakePacket(0x8D)), ElementsAre(0x8D, 0x0A, 0x13, 0x0D, 0xAB, 0x05, 0x48, 0xD8));
}

TEST(SpheroPacket, DriveWithHeadingWithTargetAndSourceMatchesThePythonClientsBytes) {
  Packet drive;
  drive.flags = 0x3A;
  drive.target_id = 0x12;
  drive.source_id = 0x01;
  drive.device_id = 0x16;
  drive.command_id = 0x07;
  drive.sequence = 1;
  drive.payload = {0x64, 0x00, 0x5A, 0x00};
  EXPECT_THAT(Encode(drive), ElementsAre(0x8D, 0x3A, 0x12, 0x01, 0x16, 0x07, 0x01, 0x64, 0x00, 0x5A, 0x00, 0xD6, 0xD8));
}

TEST(SpheroPacket, EveryDocumentedVectorDecodesToItsFields) {
  const Bytes drive = {0x8D, 0x3A, 0x12, 0x01, 0x16, 0x07, 0x01, 0x64, 0x00, 0x5A, 0x00, 0xD6, 0xD8};
  Result<Packet> packet = Decode(drive);
  COMOT_ASSERT_OK(packet);
  EXPECT_EQ(packet->flags, 0x3A);
  EXPECT_EQ(packet->target_id, 0x12);
  EXPECT_EQ(packet->source_id, 0x01);
  EXPECT_EQ(packet->device_id, 0x16);
  EXPECT_EQ(packet->command_id, 0x07);
  EXPECT_EQ(packet->sequence, 0x01);
  EXPECT_FALSE(packet->error_code.has_value());
  EXPECT_THAT(packet->payload, ElementsAre(0x64, 0x00, 0x5A, 0x00));

  Result<Packet> escaped = Decode(Bytes{0x8D, 0x0A, 0x13, 0x0D, 0xAB, 0x05, 0x48, 0xD8});
  COMOT_ASSERT_OK(escaped);
  EXPECT_EQ(*escaped, WakePacket(0x8D));

  for (const Bytes& frame : {Bytes{0x8D, 0x0A, 0x13, 0x0D, 0x00, 0xD5, 0xD8},
                             Bytes{0x8D, 0x3A, 0x12, 0x01, 0x18, 0x13, 0x03, 0x84, 0xD8},
                             Bytes{0x8D, 0x3A, 0x12, 0x01, 0x18, 0x00, 0x05, 0x00, 0x64, 0x00, 0x00, 0x01, 0x00,
                                   0x78, 0xB8, 0xD8}}) {
    Result<Packet> decoded = Decode(frame);
    COMOT_ASSERT_OK(decoded);
    EXPECT_THAT(Encode(*decoded), ElementsAreArray(frame));
  }
}

TEST(SpheroPacket, AChecksumThatIsItselfSpecialIsEscaped) {
  // Wake's checksum is 0xFF − (0x2A + seq): 0xAB at seq 0x2A, 0x8D at 0x48, 0xD8 at 0xFD.
  EXPECT_THAT(Encode(WakePacket(0x2A)), ElementsAre(0x8D, 0x0A, 0x13, 0x0D, 0x2A, 0xAB, 0x23, 0xD8));
  EXPECT_THAT(Encode(WakePacket(0x48)), ElementsAre(0x8D, 0x0A, 0x13, 0x0D, 0x48, 0xAB, 0x05, 0xD8));
  EXPECT_THAT(Encode(WakePacket(0xFD)), ElementsAre(0x8D, 0x0A, 0x13, 0x0D, 0xFD, 0xAB, 0x50, 0xD8));
  for (uint8_t sequence : {uint8_t{0x2A}, uint8_t{0x48}, uint8_t{0xFD}}) {
    Result<Packet> decoded = Decode(Encode(WakePacket(sequence)));
    COMOT_ASSERT_OK(decoded);
    EXPECT_EQ(*decoded, WakePacket(sequence));
  }
}

TEST(SpheroPacket, EachSpecialByteInThePayloadIsEscapedAndRestored) {
  Packet packet = WakePacket(0);
  packet.payload = {0xAB, 0x8D, 0xD8, 0x23, 0x05, 0x50};
  const Bytes frame = Encode(packet);
  EXPECT_THAT(frame, ElementsAre(0x8D, 0x0A, 0x13, 0x0D, 0x00, 0xAB, 0x23, 0xAB, 0x05, 0xAB, 0x50, 0x23, 0x05, 0x50,
                                 Checksum(Bytes{0x0A, 0x13, 0x0D, 0x00, 0xAB, 0x8D, 0xD8, 0x23, 0x05, 0x50}), 0xD8));
  Result<Packet> decoded = Decode(frame);
  COMOT_ASSERT_OK(decoded);
  EXPECT_EQ(*decoded, packet);
}

TEST(SpheroPacket, AResponseRoundTripsWithItsErrorCodeAndAddresses) {
  Packet response;
  response.flags = kIsResponse | kHasTargetId | kHasSourceId;
  response.target_id = 0x01;
  response.source_id = 0x12;
  response.device_id = 0x13;
  response.command_id = 0x03;
  response.sequence = 0xD8;
  response.error_code = ErrorCode::kBusy;
  response.payload = {0x01, 0x6F};
  Result<Packet> decoded = Decode(Encode(response));
  COMOT_ASSERT_OK(decoded);
  EXPECT_EQ(*decoded, response);
}

TEST(SpheroPacket, EncodeWritesFlagsThatAgreeWithTheFieldsPresent) {
  Packet packet = WakePacket(7);
  packet.flags = kHasTargetId | kHasSourceId | kIsResponse | kHasExtendedFlags | kRequestsResponse;
  EXPECT_EQ(WireFlags(packet), kRequestsResponse);
  packet.source_id = 0x01;
  packet.error_code = ErrorCode::kSuccess;
  EXPECT_EQ(WireFlags(packet), kRequestsResponse | kHasSourceId | kIsResponse);
  EXPECT_EQ(Encode(packet)[1], WireFlags(packet));
}

TEST(SpheroPacket, ABadChecksumIsRejectedNamingExpectedAndReceived) {
  EXPECT_THAT(DecodeError({0x8D, 0x0A, 0x13, 0x0D, 0x00, 0xD4, 0xD8}),
              HasSubstr("bad checksum: expected 0xD5, got 0xD4"));
  // A flipped payload bit changes what the checksum should be.
  EXPECT_THAT(DecodeError({0x8D, 0x0A, 0x13, 0x0D, 0x01, 0xD5, 0xD8}),
              HasSubstr("bad checksum: expected 0xD4, got 0xD5"));
}

TEST(SpheroPacket, ExtendedFlagsAreRejected) {
  EXPECT_THAT(DecodeError(FrameAround({0x8A, 0x13, 0x0D, 0x00})),
              HasSubstr("extended flags (0x80) are not supported"));
}

TEST(SpheroPacket, AnEscapeRightBeforeEopIsRejectedAsDangling) {
  EXPECT_THAT(DecodeError({0x8D, 0x0A, 0x13, 0x0D, 0x00, 0xD5, 0xAB, 0xD8}), HasSubstr("dangling escape"));
}

TEST(SpheroPacket, AnEscapeOfAByteThatNeedsNoEscapingIsRejected) {
  EXPECT_THAT(DecodeError({0x8D, 0x0A, 0x13, 0x0D, 0xAB, 0x11, 0x48, 0xD8}),
              HasSubstr("invalid escaped byte 0x11"));
  // 0xA3 | 0x88 is 0xAB too, but no encoder writes it.
  EXPECT_THAT(DecodeError({0x8D, 0x0A, 0x13, 0x0D, 0xAB, 0xA3, 0x48, 0xD8}),
              HasSubstr("invalid escaped byte 0xA3"));
}

TEST(SpheroPacket, FramesTooShortForAnyHeaderAreRejected) {
  EXPECT_THAT(DecodeError({}), HasSubstr("too short"));
  EXPECT_THAT(DecodeError({0x8D, 0xD8}), HasSubstr("too short"));
  EXPECT_THAT(DecodeError({0x8D, 0x0A, 0x13, 0xD8}), HasSubstr("too short"));
}

TEST(SpheroPacket, FramesTooShortForTheFieldsTheirFlagsAnnounceAreRejected) {
  // Target and source announced, but only one byte follows them before CHK.
  EXPECT_THAT(DecodeError(FrameAround({0x3A, 0x12, 0x01, 0x16})), HasSubstr("too short for flags 0x3A"));
  // A response without its ERR byte.
  EXPECT_THAT(DecodeError(FrameAround({0x01, 0x13, 0x03, 0x00})), HasSubstr("too short for flags 0x01"));
}

TEST(SpheroPacket, AFrameWithoutSopOrEopIsRejected) {
  EXPECT_THAT(DecodeError({0x0A, 0x13, 0x0D, 0x00, 0xD5, 0xD8}), HasSubstr("missing SOP (0x8D)"));
  EXPECT_THAT(DecodeError({0x8D, 0x0A, 0x13, 0x0D, 0x00, 0xD5}), HasSubstr("missing EOP (0xD8)"));
  EXPECT_THAT(DecodeError({0x8D}), HasSubstr("missing EOP"));
}

TEST(SpheroPacket, AnUnescapedSopOrEopInsideTheFrameIsRejected) {
  EXPECT_THAT(DecodeError({0x8D, 0x0A, 0x13, 0x0D, 0x8D, 0x48, 0xD8}), HasSubstr("unescaped 0x8D at byte 4"));
  EXPECT_THAT(DecodeError({0x8D, 0x0A, 0x13, 0xD8, 0x0D, 0x00, 0xD5, 0xD8}), HasSubstr("unescaped 0xD8 at byte 3"));
}

TEST(SpheroPacket, ErrorCodesHaveTheirDocumentedNames) {
  const std::vector<std::string_view> names = {"success",         "bad device id", "bad command id",
                                               "not implemented", "restricted",    "bad data length",
                                               "failed",          "bad parameter value", "busy",
                                               "bad target id",   "target unavailable"};
  for (size_t code = 0; code < names.size(); ++code) {
    EXPECT_EQ(ErrorCodeName(static_cast<ErrorCode>(code)), names[code]) << code;
  }
  EXPECT_EQ(ErrorCodeName(static_cast<ErrorCode>(11)), "unknown error code");
}

TEST(SpheroPacket, FieldsAreWrittenAndReadBigEndian) {
  Bytes bytes;
  AppendU16(bytes, 0x1234);
  AppendU32(bytes, 0x00010078);
  AppendFloat32(bytes, 1.0f);
  AppendFloat32(bytes, -2.5f);
  EXPECT_THAT(bytes, ElementsAre(0x12, 0x34, 0x00, 0x01, 0x00, 0x78, 0x3F, 0x80, 0x00, 0x00, 0xC0, 0x20, 0x00, 0x00));
  EXPECT_EQ(ReadU16(bytes, 0), 0x1234);
  EXPECT_EQ(ReadU32(bytes, 2), 0x00010078u);
  EXPECT_EQ(ReadFloat32(bytes, 6), 1.0f);
  EXPECT_EQ(ReadFloat32(bytes, 10), -2.5f);
}

TEST(SpheroPacket, BytesAreShownInHex) {
  EXPECT_EQ(HexByte(0x0A), "0x0A");
  EXPECT_EQ(HexBytes(Bytes{0x8D, 0x0A, 0xD8}), "8D 0A D8");
  EXPECT_EQ(HexBytes(Bytes{}), "");
}

}  // namespace
}  // namespace comot::sphero
