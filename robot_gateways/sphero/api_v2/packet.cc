#include "robot_gateways/sphero/api_v2/packet.h"

#include <bit>
#include <limits>
#include <numeric>

namespace comot::sphero {
namespace {

constexpr std::string_view kFrameError = "sphero frame: ";
// FLAGS DID CID SEQ CHK: what lies between SOP and EOP when no optional field is present.
constexpr size_t kMinimumBody = 5;

bool NeedsEscape(uint8_t byte) { return byte == kStartOfPacket || byte == kEndOfPacket || byte == kEscape; }

void AppendEscaped(std::vector<uint8_t>& out, uint8_t byte) {
  if (NeedsEscape(byte)) {
    out.push_back(kEscape);
    out.push_back(static_cast<uint8_t>(byte & ~kEscapedBits));
  } else {
    out.push_back(byte);
  }
}

// The byte an escape stands for, or nothing when `escaped` is not one Encode writes: accepting
// others (say 0xA3, which also becomes 0xAB with the bits set) would admit frames no client sends.
std::optional<uint8_t> Unescape(uint8_t escaped) {
  for (uint8_t special : {kEscape, kStartOfPacket, kEndOfPacket}) {
    if (escaped == static_cast<uint8_t>(special & ~kEscapedBits)) return special;
  }
  return std::nullopt;
}

Status FrameError(const std::string& what) { return Status::InvalidArgument(std::string(kFrameError) + what); }

// The bytes between SOP and EOP with escapes resolved.
Result<std::vector<uint8_t>> UnescapeBody(std::span<const uint8_t> frame) {
  std::vector<uint8_t> body;
  body.reserve(frame.size());
  const size_t end = frame.size() - 1;  // index of EOP
  for (size_t i = 1; i < end; ++i) {
    const uint8_t byte = frame[i];
    if (byte == kStartOfPacket || byte == kEndOfPacket) {
      return FrameError("unescaped " + HexByte(byte) + " at byte " + std::to_string(i) + " inside the frame");
    }
    if (byte != kEscape) {
      body.push_back(byte);
      continue;
    }
    if (i + 1 == end) return FrameError("dangling escape (0xAB) right before EOP");
    const std::optional<uint8_t> original = Unescape(frame[i + 1]);
    if (!original) {
      return FrameError("invalid escaped byte " + HexByte(frame[i + 1]) + " after the escape (0xAB) at byte " +
                        std::to_string(i) + "; only 0x23, 0x05 and 0x50 are escapes");
    }
    body.push_back(*original);
    ++i;
  }
  return body;
}

}  // namespace

std::string_view ErrorCodeName(ErrorCode code) {
  switch (code) {
    case ErrorCode::kSuccess: return "success";
    case ErrorCode::kBadDeviceId: return "bad device id";
    case ErrorCode::kBadCommandId: return "bad command id";
    case ErrorCode::kNotImplemented: return "not implemented";
    case ErrorCode::kRestricted: return "restricted";
    case ErrorCode::kBadDataLength: return "bad data length";
    case ErrorCode::kFailed: return "failed";
    case ErrorCode::kBadParameterValue: return "bad parameter value";
    case ErrorCode::kBusy: return "busy";
    case ErrorCode::kBadTargetId: return "bad target id";
    case ErrorCode::kTargetUnavailable: return "target unavailable";
  }
  return "unknown error code";
}

uint8_t WireFlags(const Packet& packet) {
  uint8_t flags = packet.flags & static_cast<uint8_t>(~(kHasTargetId | kHasSourceId | kIsResponse | kHasExtendedFlags));
  if (packet.target_id) flags |= kHasTargetId;
  if (packet.source_id) flags |= kHasSourceId;
  if (packet.error_code) flags |= kIsResponse;
  return flags;
}

uint8_t Checksum(std::span<const uint8_t> unescaped_body) {
  const unsigned sum = std::accumulate(unescaped_body.begin(), unescaped_body.end(), 0u);
  return static_cast<uint8_t>(0xFF - (sum & 0xFF));
}

std::vector<uint8_t> Encode(const Packet& packet) {
  std::vector<uint8_t> body;
  body.reserve(8 + packet.payload.size());
  body.push_back(WireFlags(packet));
  if (packet.target_id) body.push_back(*packet.target_id);
  if (packet.source_id) body.push_back(*packet.source_id);
  body.push_back(packet.device_id);
  body.push_back(packet.command_id);
  body.push_back(packet.sequence);
  if (packet.error_code) body.push_back(static_cast<uint8_t>(*packet.error_code));
  body.insert(body.end(), packet.payload.begin(), packet.payload.end());
  body.push_back(Checksum(body));

  std::vector<uint8_t> frame;
  frame.reserve(2 + 2 * body.size());
  frame.push_back(kStartOfPacket);
  for (uint8_t byte : body) AppendEscaped(frame, byte);
  frame.push_back(kEndOfPacket);
  return frame;
}

Result<Packet> Decode(std::span<const uint8_t> frame) {
  if (frame.empty()) return FrameError("too short (0 bytes)");
  if (frame.front() != kStartOfPacket) {
    return FrameError("missing SOP (0x8D): the frame starts with " + HexByte(frame.front()));
  }
  if (frame.size() < 2 || frame.back() != kEndOfPacket) {
    return FrameError("missing EOP (0xD8): the frame ends with " + HexByte(frame.back()));
  }
  Result<std::vector<uint8_t>> unescaped = UnescapeBody(frame);
  if (!unescaped.ok()) return unescaped.status();
  const std::vector<uint8_t>& body = *unescaped;
  if (body.size() < kMinimumBody) {
    return FrameError("too short (" + std::to_string(body.size()) +
                      " bytes between SOP and EOP; the least is 5: FLAGS DID CID SEQ CHK)");
  }

  const std::span<const uint8_t> checked(body.data(), body.size() - 1);
  const uint8_t expected = Checksum(checked);
  if (body.back() != expected) {
    return FrameError("bad checksum: expected " + HexByte(expected) + ", got " + HexByte(body.back()));
  }

  Packet packet;
  packet.flags = body[0];
  if (packet.flags & kHasExtendedFlags) {
    return FrameError("extended flags (0x80) are not supported (flags " + HexByte(packet.flags) + ")");
  }
  const bool has_target = packet.flags & kHasTargetId;
  const bool has_source = packet.flags & kHasSourceId;
  const bool is_response = packet.flags & kIsResponse;
  const size_t header = 4 + size_t{has_target} + size_t{has_source} + size_t{is_response};
  if (checked.size() < header) {
    return FrameError("too short for flags " + HexByte(packet.flags) + " (" + std::to_string(checked.size()) +
                      " bytes before CHK; the header alone needs " + std::to_string(header) + ")");
  }

  size_t at = 1;
  if (has_target) packet.target_id = body[at++];
  if (has_source) packet.source_id = body[at++];
  packet.device_id = body[at++];
  packet.command_id = body[at++];
  packet.sequence = body[at++];
  if (is_response) packet.error_code = static_cast<ErrorCode>(body[at++]);
  packet.payload.assign(checked.begin() + static_cast<std::ptrdiff_t>(at), checked.end());
  return packet;
}

void AppendU16(std::vector<uint8_t>& out, uint16_t value) {
  out.push_back(static_cast<uint8_t>(value >> 8));
  out.push_back(static_cast<uint8_t>(value));
}

void AppendU32(std::vector<uint8_t>& out, uint32_t value) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<uint8_t>(value >> shift));
}

void AppendFloat32(std::vector<uint8_t>& out, float value) {
  static_assert(sizeof(float) == 4 && std::numeric_limits<float>::is_iec559);
  AppendU32(out, std::bit_cast<uint32_t>(value));
}

uint16_t ReadU16(std::span<const uint8_t> bytes, size_t offset) {
  return static_cast<uint16_t>((bytes[offset] << 8) | bytes[offset + 1]);
}

uint32_t ReadU32(std::span<const uint8_t> bytes, size_t offset) {
  uint32_t value = 0;
  for (size_t i = 0; i < 4; ++i) value = (value << 8) | bytes[offset + i];
  return value;
}

float ReadFloat32(std::span<const uint8_t> bytes, size_t offset) {
  return std::bit_cast<float>(ReadU32(bytes, offset));
}

std::string HexByte(uint8_t byte) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  return {'0', 'x', kDigits[byte >> 4], kDigits[byte & 0x0F]};
}

std::string HexBytes(std::span<const uint8_t> bytes) {
  static constexpr char kDigits[] = "0123456789ABCDEF";
  std::string text;
  text.reserve(bytes.size() * 3);
  for (uint8_t byte : bytes) {
    if (!text.empty()) text.push_back(' ');
    text.push_back(kDigits[byte >> 4]);
    text.push_back(kDigits[byte & 0x0F]);
  }
  return text;
}

}  // namespace comot::sphero
