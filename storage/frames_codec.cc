#include "storage/frames_codec.h"

#include <bit>
#include <cmath>
#include <limits>
#include <string>

namespace comot {
namespace {

constexpr std::size_t kValuesPerRobotFrame = 4;  // x, y, vx, vy

void AppendLittleEndian(std::uint64_t bits, int bytes, std::vector<std::uint8_t>& out) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
}

std::uint64_t ReadLittleEndian(const std::uint8_t* in, int bytes) {
  std::uint64_t bits = 0;
  for (int i = 0; i < bytes; ++i) bits |= static_cast<std::uint64_t>(in[i]) << (8 * i);
  return bits;
}

float ReadFloat(const std::uint8_t* in) {
  return std::bit_cast<float>(static_cast<std::uint32_t>(ReadLittleEndian(in, 4)));
}

double ReadDouble(const std::uint8_t* in) { return std::bit_cast<double>(ReadLittleEndian(in, 8)); }

bool FitsFloat(double value) {
  return std::isfinite(value) && std::fabs(value) <= std::numeric_limits<float>::max();
}

std::string Where(std::size_t frame, std::size_t robot) {
  return "frame " + std::to_string(frame) + " robot " + std::to_string(robot);
}

// Whether the blob carries per-frame seconds, or an error when its size fits neither layout.
Result<bool> HasSeconds(std::size_t blob_size, int robots, int frames) {
  if (robots <= 0) return Status::InvalidArgument("robots must be positive, got " + std::to_string(robots));
  if (frames <= 0) return Status::InvalidArgument("frames must be positive, got " + std::to_string(frames));
  const auto frame_count = static_cast<std::size_t>(frames);
  const std::size_t positions_per_frame = static_cast<std::size_t>(robots) * kBytesPerRobotFrame;
  // Divides instead of multiplying, so absurd robot and frame counts cannot overflow.
  if (blob_size % frame_count == 0) {
    const std::size_t per_frame = blob_size / frame_count;
    if (per_frame == positions_per_frame) return false;
    if (per_frame == positions_per_frame + kBytesPerFrameSeconds) return true;
  }
  return Status::InvalidArgument("frames_blob has " + std::to_string(blob_size) + " bytes, but " +
                                 std::to_string(robots) + " robots × " + std::to_string(frames) +
                                 " frames need 16 bytes per robot and frame (plus 8 per frame with seconds)");
}

}  // namespace

Result<std::vector<std::uint8_t>> EncodeFrames(const std::vector<SwarmFrame>& frames,
                                               std::span<const double> seconds) {
  if (frames.empty()) return Status::InvalidArgument("frames: a window needs at least one frame");
  const std::size_t robots = frames.front().size();
  if (robots == 0) return Status::InvalidArgument("frames: a window needs at least one robot");
  if (!seconds.empty() && seconds.size() != frames.size()) {
    return Status::InvalidArgument("seconds: " + std::to_string(seconds.size()) + " timestamps for " +
                                   std::to_string(frames.size()) + " frames");
  }
  std::vector<std::uint8_t> blob;
  blob.reserve(frames.size() * (robots * kBytesPerRobotFrame + (seconds.empty() ? 0 : kBytesPerFrameSeconds)));
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const SwarmFrame& frame = frames[f];
    if (frame.x.size() != robots || frame.y.size() != robots || frame.vx.size() != robots ||
        frame.vy.size() != robots) {
      return Status::InvalidArgument("frames: frame " + std::to_string(f) +
                                     " does not hold x, y, vx and vy for each of the " + std::to_string(robots) +
                                     " robots of frame 0");
    }
    for (std::size_t r = 0; r < robots; ++r) {
      for (const double value : {frame.x[r], frame.y[r], frame.vx[r], frame.vy[r]}) {
        if (!FitsFloat(value)) {
          return Status::InvalidArgument("frames: " + Where(f, r) + " has a non-finite or out-of-range value");
        }
        AppendLittleEndian(std::bit_cast<std::uint32_t>(static_cast<float>(value)), 4, blob);
      }
    }
  }
  for (std::size_t f = 0; f < seconds.size(); ++f) {
    if (!std::isfinite(seconds[f])) {
      return Status::InvalidArgument("seconds: frame " + std::to_string(f) + " has a non-finite timestamp");
    }
    AppendLittleEndian(std::bit_cast<std::uint64_t>(seconds[f]), 8, blob);
  }
  return blob;
}

Status ValidateFramesBlob(std::span<const std::uint8_t> blob, int robots, int frames) {
  Result<bool> has_seconds = HasSeconds(blob.size(), robots, frames);
  if (!has_seconds.ok()) return has_seconds.status();
  const std::size_t robot_count = static_cast<std::size_t>(robots);
  const std::size_t frame_count = static_cast<std::size_t>(frames);
  const std::uint8_t* cursor = blob.data();
  for (std::size_t f = 0; f < frame_count; ++f) {
    for (std::size_t r = 0; r < robot_count; ++r) {
      for (std::size_t v = 0; v < kValuesPerRobotFrame; ++v, cursor += 4) {
        if (!std::isfinite(ReadFloat(cursor))) {
          return Status::InvalidArgument("frames_blob: " + Where(f, r) + " has a non-finite value");
        }
      }
    }
  }
  if (*has_seconds) {
    for (std::size_t f = 0; f < frame_count; ++f, cursor += 8) {
      if (!std::isfinite(ReadDouble(cursor))) {
        return Status::InvalidArgument("frames_blob: frame " + std::to_string(f) + " has a non-finite timestamp");
      }
    }
  }
  return Status::Ok();
}

Result<DecodedFrames> DecodeFrames(std::span<const std::uint8_t> blob, int robots, int frames) {
  Result<bool> has_seconds = HasSeconds(blob.size(), robots, frames);
  if (!has_seconds.ok()) return has_seconds.status();
  const std::size_t robot_count = static_cast<std::size_t>(robots);
  DecodedFrames decoded;
  decoded.frames.resize(static_cast<std::size_t>(frames));
  const std::uint8_t* cursor = blob.data();
  for (SwarmFrame& frame : decoded.frames) {
    frame.Resize(robot_count);
    for (std::size_t r = 0; r < robot_count; ++r, cursor += kBytesPerRobotFrame) {
      frame.x[r] = ReadFloat(cursor);
      frame.y[r] = ReadFloat(cursor + 4);
      frame.vx[r] = ReadFloat(cursor + 8);
      frame.vy[r] = ReadFloat(cursor + 12);
    }
  }
  if (*has_seconds) {
    decoded.seconds.resize(decoded.frames.size());
    for (double& second : decoded.seconds) {
      second = ReadDouble(cursor);
      cursor += kBytesPerFrameSeconds;
    }
  }
  return decoded;
}

}  // namespace comot
