// Packet: one Sphero API v2 message, and its wire form (docs/sphero-api-v2.md, "Framing"):
//   SOP FLAGS [TID] [SID] DID CID SEQ [ERR] DATA… CHK EOP
// Encode and Decode are exact inverses for every Packet whose flags equal its WireFlags (as the
// command builders and Decode guarantee): Decode(Encode(p)) == p. Decode never reads outside the
// frame it is given and rejects anything it cannot account for byte by byte — a bad checksum, an
// escape that is cut off or escapes a byte that never needs escaping, a stray SOP/EOP, extended
// flags — with a message naming the problem, because a misread packet would steer a robot.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/status.h"

namespace comot::sphero {

inline constexpr uint8_t kStartOfPacket = 0x8D;
inline constexpr uint8_t kEndOfPacket = 0xD8;
inline constexpr uint8_t kEscape = 0xAB;
// An escaped byte is sent with these bits cleared, so it can never be mistaken for SOP, EOP or ESC.
inline constexpr uint8_t kEscapedBits = 0x88;

// FLAGS bits.
inline constexpr uint8_t kIsResponse = 0x01;
inline constexpr uint8_t kRequestsResponse = 0x02;
inline constexpr uint8_t kRequestsOnlyErrorResponse = 0x04;
inline constexpr uint8_t kResetsInactivityTimeout = 0x08;
inline constexpr uint8_t kHasTargetId = 0x10;
inline constexpr uint8_t kHasSourceId = 0x20;
inline constexpr uint8_t kHasExtendedFlags = 0x80;  // no client documents its layout: rejected

// Robots send asynchronous messages (sensor streams) with this sequence number; commands use 0…254.
inline constexpr uint8_t kAsyncSequence = 0xFF;

// The ERR byte of a response. Values beyond kTargetUnavailable can arrive and are kept as they are.
enum class ErrorCode : uint8_t {
  kSuccess = 0,
  kBadDeviceId = 1,
  kBadCommandId = 2,
  kNotImplemented = 3,
  kRestricted = 4,
  kBadDataLength = 5,
  kFailed = 6,
  kBadParameterValue = 7,
  kBusy = 8,
  kBadTargetId = 9,
  kTargetUnavailable = 10,
};

// "success", "bad device id", …, "target unavailable"; "unknown error code" beyond 10.
std::string_view ErrorCodeName(ErrorCode code);

struct Packet {
  uint8_t flags = 0;
  std::optional<uint8_t> target_id;  // present on the wire iff flags has kHasTargetId
  std::optional<uint8_t> source_id;  // present on the wire iff flags has kHasSourceId
  uint8_t device_id = 0;
  uint8_t command_id = 0;
  uint8_t sequence = 0;
  std::optional<ErrorCode> error_code;  // present on the wire iff flags has kIsResponse
  std::vector<uint8_t> payload;

  bool is_response() const { return (flags & kIsResponse) != 0; }
  bool operator==(const Packet&) const = default;
};

// The FLAGS byte Encode writes: `packet.flags` with kHasTargetId, kHasSourceId and kIsResponse set
// exactly when target_id, source_id and error_code are present, and kHasExtendedFlags cleared. The
// fields decide because they decide which bytes are written; a frame whose flags disagreed with its
// bytes, or that carried extended flags, could not be decoded again.
uint8_t WireFlags(const Packet& packet);

// The complete frame, SOP to EOP, escaped.
std::vector<uint8_t> Encode(const Packet& packet);

// One complete frame, SOP first and EOP last, as Encode produces it. Errors are INVALID_ARGUMENT.
Result<Packet> Decode(std::span<const uint8_t> frame);

// 0xFF − (sum of `unescaped_body` mod 256): the CHK byte for FLAGS … last DATA byte.
uint8_t Checksum(std::span<const uint8_t> unescaped_body);

// Big-endian field writers, appending to a payload.
void AppendU16(std::vector<uint8_t>& out, uint16_t value);
void AppendU32(std::vector<uint8_t>& out, uint32_t value);
void AppendFloat32(std::vector<uint8_t>& out, float value);  // IEEE-754 binary32

// Big-endian field readers. The caller checks the length first: `offset + width <= bytes.size()`
// (2 for U16, 4 for U32 and Float32); parsers validate a payload's length once, up front.
uint16_t ReadU16(std::span<const uint8_t> bytes, size_t offset);
uint32_t ReadU32(std::span<const uint8_t> bytes, size_t offset);
float ReadFloat32(std::span<const uint8_t> bytes, size_t offset);

// "0x8D" — and "8D 0A 13 0D 00 D5 D8" — for messages and test failures.
std::string HexByte(uint8_t byte);
std::string HexBytes(std::span<const uint8_t> bytes);

}  // namespace comot::sphero
