// Reassembly of BLE notifications into packets (docs/sphero-api-v2.md, "GATT"): any split of a
// valid stream yields the same packets, and cut-off, corrupt, overlong or random input is counted,
// never glued onto the next packet.
#include "robot_gateways/sphero/api_v2/reassembler.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "robot_gateways/sphero/api_v2/commands.h"

namespace comot::sphero {
namespace {

using ::testing::ElementsAreArray;
using ::testing::HasSubstr;
using ::testing::IsEmpty;

using Bytes = std::vector<uint8_t>;

Packet BatteryResponse() {
  Packet response;
  response.flags = kIsResponse | kHasTargetId | kHasSourceId;
  response.target_id = kClientSourceId;
  response.source_id = kBoltSecondaryProcessor;
  response.device_id = kDevicePower;
  response.command_id = kPowerGetBatteryVoltage;
  response.sequence = 0xAB;
  response.error_code = ErrorCode::kSuccess;
  response.payload = {0x01, 0x6F};
  return response;
}

Packet SensorStream() {
  Packet stream;
  stream.flags = kHasTargetId | kHasSourceId;
  stream.target_id = kClientSourceId;
  stream.source_id = kBoltSecondaryProcessor;
  stream.device_id = kDeviceSensor;
  stream.command_id = kSensorStreamingData;
  stream.sequence = kAsyncSequence;
  for (uint32_t bits : {0x42B48DD8u, 0x3FAB0000u, 0xBF000000u, 0x3E000000u, 0x00000000u}) {
    AppendU32(stream.payload, bits);
  }
  return stream;
}

// Several packets as one robot would send them, escapes included.
std::vector<Packet> StreamPackets() {
  return {Wake(0x8D), DriveWithHeading(1, 100, 90, 0), BatteryResponse(), SensorStream(), ResetLocator(3),
          Wake(0x2A)};
}

Bytes Concatenate(const std::vector<Packet>& packets) {
  Bytes bytes;
  for (const Packet& packet : packets) {
    const Bytes frame = Encode(packet);
    bytes.insert(bytes.end(), frame.begin(), frame.end());
  }
  return bytes;
}

std::vector<Packet> FeedInPieces(Reassembler& reassembler, const Bytes& bytes, const std::vector<size_t>& cuts) {
  std::vector<Packet> packets;
  size_t begin = 0;
  for (size_t end : cuts) {
    for (Packet& packet : reassembler.Feed(std::span(bytes).subspan(begin, end - begin))) packets.push_back(packet);
    begin = end;
  }
  for (Packet& packet : reassembler.Feed(std::span(bytes).subspan(begin))) packets.push_back(packet);
  return packets;
}

TEST(SpheroReassembler, AStreamSplitInTwoAtEveryPositionYieldsEveryPacket) {
  const std::vector<Packet> expected = StreamPackets();
  const Bytes bytes = Concatenate(expected);
  for (size_t cut = 0; cut <= bytes.size(); ++cut) {
    Reassembler reassembler;
    EXPECT_THAT(FeedInPieces(reassembler, bytes, {cut}), ElementsAreArray(expected)) << "cut at " << cut;
    EXPECT_EQ(reassembler.counters().bad_frames, 0u);
    EXPECT_EQ(reassembler.counters().skipped_bytes, 0u);
    EXPECT_EQ(reassembler.partial_frame_bytes(), 0u);
  }
}

TEST(SpheroReassembler, AStreamSplitInThreeAtEveryPairOfPositionsYieldsEveryPacket) {
  const std::vector<Packet> expected = StreamPackets();
  const Bytes bytes = Concatenate(expected);
  for (size_t first = 0; first <= bytes.size(); ++first) {
    for (size_t second = first; second <= bytes.size(); ++second) {
      Reassembler reassembler;
      ASSERT_THAT(FeedInPieces(reassembler, bytes, {first, second}), ElementsAreArray(expected))
          << "cuts at " << first << " and " << second;
      ASSERT_EQ(reassembler.counters().bad_frames, 0u);
    }
  }
}

TEST(SpheroReassembler, OneByteANotificationYieldsEveryPacketAsItsEopArrives) {
  const std::vector<Packet> expected = StreamPackets();
  const Bytes bytes = Concatenate(expected);
  Reassembler reassembler;
  std::vector<Packet> packets;
  for (size_t i = 0; i < bytes.size(); ++i) {
    std::vector<Packet> completed = reassembler.Feed(std::span(bytes).subspan(i, 1));
    EXPECT_EQ(completed.size(), bytes[i] == kEndOfPacket ? 1u : 0u) << "byte " << i;
    for (Packet& packet : completed) packets.push_back(packet);
  }
  EXPECT_THAT(packets, ElementsAreArray(expected));
  EXPECT_EQ(reassembler.counters().packets_decoded, expected.size());
  EXPECT_EQ(reassembler.counters().bytes_received, bytes.size());
  EXPECT_THAT(reassembler.recent_problems(), IsEmpty());
}

TEST(SpheroReassembler, AFrameCutOffByTheNextSopIsDroppedAndTheNextPacketStillDecodes) {
  const Bytes drive = Encode(DriveWithHeading(1, 100, 90, 0));
  Bytes bytes(drive.begin(), drive.begin() + 6);
  const Bytes reset = Encode(ResetLocator(3));
  bytes.insert(bytes.end(), reset.begin(), reset.end());

  Reassembler reassembler;
  const std::vector<Packet> packets = reassembler.Feed(bytes);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(packets[0], ResetLocator(3));
  EXPECT_EQ(reassembler.counters().bad_frames, 1u);
  ASSERT_EQ(reassembler.recent_problems().size(), 1u);
  EXPECT_THAT(reassembler.recent_problems().back(), HasSubstr("cut off by a new SOP"));
  EXPECT_THAT(reassembler.recent_problems().back(), HasSubstr("8D 3A 12 01 16 07"));
}

TEST(SpheroReassembler, BytesBeforeTheFirstSopAreSkippedAndCounted) {
  Bytes bytes = {0x00, 0x11, kEndOfPacket, kEscape, 0x23};
  const Bytes wake = Encode(Wake(0));
  bytes.insert(bytes.end(), wake.begin(), wake.end());

  Reassembler reassembler;
  const std::vector<Packet> packets = reassembler.Feed(bytes);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(packets[0], Wake(0));
  EXPECT_EQ(reassembler.counters().skipped_bytes, 5u);
  EXPECT_EQ(reassembler.counters().bad_frames, 0u);
}

TEST(SpheroReassembler, ACorruptedByteCountsAsABadChecksumAndTheNextPacketIsFine) {
  Bytes bytes = Encode(DriveWithHeading(1, 100, 90, 0));
  bytes[7] ^= 0x01;  // speed 100 becomes 101
  const Bytes reset = Encode(ResetLocator(3));
  bytes.insert(bytes.end(), reset.begin(), reset.end());

  Reassembler reassembler;
  const std::vector<Packet> packets = reassembler.Feed(bytes);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(packets[0], ResetLocator(3));
  EXPECT_EQ(reassembler.counters().bad_frames, 1u);
  EXPECT_EQ(reassembler.counters().packets_decoded, 1u);
  ASSERT_EQ(reassembler.recent_problems().size(), 1u);
  EXPECT_THAT(reassembler.recent_problems().back(), HasSubstr("bad checksum: expected 0xD5, got 0xD6"));
}

TEST(SpheroReassembler, AFrameLongerThanTheBoundIsDroppedAndItsTailSkipped) {
  Reassembler reassembler(/*max_frame_bytes=*/16);
  Bytes bytes = {kStartOfPacket};
  bytes.insert(bytes.end(), 20, 0x01);
  const Bytes wake = Encode(Wake(0));
  bytes.insert(bytes.end(), wake.begin(), wake.end());

  const std::vector<Packet> packets = reassembler.Feed(bytes);
  ASSERT_EQ(packets.size(), 1u);
  EXPECT_EQ(packets[0], Wake(0));
  EXPECT_EQ(reassembler.counters().bad_frames, 1u);
  EXPECT_EQ(reassembler.counters().skipped_bytes, 21u - 16u);
  ASSERT_EQ(reassembler.recent_problems().size(), 1u);
  EXPECT_THAT(reassembler.recent_problems().back(), HasSubstr("longer than 16 bytes without EOP"));
}

TEST(SpheroReassembler, AFrameOfExactlyTheBoundStillDecodes) {
  Packet packet = Wake(0);
  packet.payload.assign(9, 0x01);  // 7 + 9 = 16 bytes framed
  const Bytes frame = Encode(packet);
  ASSERT_EQ(frame.size(), 16u);

  Reassembler reassembler(/*max_frame_bytes=*/16);
  EXPECT_THAT(reassembler.Feed(frame), ElementsAreArray({packet}));
  packet.payload.push_back(0x01);
  EXPECT_THAT(reassembler.Feed(Encode(packet)), IsEmpty());
  EXPECT_EQ(reassembler.counters().bad_frames, 1u);
}

TEST(SpheroReassembler, OnlyTheMostRecentProblemsAreKept) {
  Reassembler reassembler;
  for (uint8_t sequence = 0; sequence < 10; ++sequence) {
    Bytes frame = Encode(ResetLocator(sequence));
    frame[frame.size() - 2] ^= 0x01;
    reassembler.Feed(frame);
  }
  EXPECT_EQ(reassembler.counters().bad_frames, 10u);
  ASSERT_EQ(reassembler.recent_problems().size(), Reassembler::kDefaultProblemsKept);
  EXPECT_THAT(reassembler.recent_problems().front(), HasSubstr("8D 3A 12 01 18 13 02"));
  EXPECT_THAT(reassembler.recent_problems().back(), HasSubstr("8D 3A 12 01 18 13 09"));
}

TEST(SpheroReassembler, DiscardingAPartialFrameForgetsItWithoutCountingIt) {
  const Bytes wake = Encode(Wake(0));
  Reassembler reassembler;
  reassembler.Feed(std::span(wake).first(4));
  EXPECT_EQ(reassembler.partial_frame_bytes(), 4u);
  reassembler.DiscardPartialFrame();
  EXPECT_EQ(reassembler.partial_frame_bytes(), 0u);
  EXPECT_THAT(reassembler.Feed(std::span(wake).subspan(4)), IsEmpty());
  EXPECT_THAT(reassembler.Feed(wake), ElementsAreArray({Wake(0)}));
  EXPECT_EQ(reassembler.counters().bad_frames, 0u);
  EXPECT_EQ(reassembler.counters().skipped_bytes, wake.size() - 4);
}

TEST(SpheroReassembler, TenThousandRandomBytesNeverCrashAndKeepTheCountersConsistent) {
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<size_t> chunk(1, 20);
  Bytes garbage(10000);
  // Plenty of SOPs, EOPs and escapes, so the reassembler really starts and ends frames.
  const uint8_t specials[] = {kStartOfPacket, kEndOfPacket, kEscape};
  for (uint8_t& b : garbage) b = byte(rng) < 64 ? specials[byte(rng) % 3] : static_cast<uint8_t>(byte(rng));
  const auto sops = static_cast<uint64_t>(std::count(garbage.begin(), garbage.end(), kStartOfPacket));

  Reassembler reassembler;
  uint64_t returned = 0;
  for (size_t at = 0; at < garbage.size();) {
    const size_t size = std::min(chunk(rng), garbage.size() - at);
    for (const Packet& packet : reassembler.Feed(std::span(garbage).subspan(at, size))) {
      ++returned;
      // Whatever got through is a genuine packet: it survives the codec again.
      Result<Packet> again = Decode(Encode(packet));
      ASSERT_TRUE(again.ok()) << again.status().message();
      EXPECT_EQ(*again, packet);
    }
    at += size;
  }
  const ReassemblerCounters& counters = reassembler.counters();
  EXPECT_EQ(counters.bytes_received, garbage.size());
  EXPECT_EQ(counters.packets_decoded, returned);
  EXPECT_GT(counters.bad_frames, 0u);
  EXPECT_LE(counters.packets_decoded + counters.bad_frames, sops);
  EXPECT_LE(counters.skipped_bytes + reassembler.partial_frame_bytes(), garbage.size());
  EXPECT_EQ(reassembler.recent_problems().size(), std::min<uint64_t>(counters.bad_frames, 8));

  // After all that, a real packet still comes through.
  reassembler.Feed(Encode(Wake(1)));
  EXPECT_THAT(reassembler.Feed(Encode(Wake(2))), ElementsAreArray({Wake(2)}));
}

}  // namespace
}  // namespace comot::sphero
