// The compact on-disk form of a telemetry window's frames. A window of R robots × F frames takes
// 16·R·F bytes: for each frame, for each robot, x, y, vx, vy as IEEE-754 float32, little-endian
// regardless of the host. When the gateway sent per-frame timestamps, F float64 seconds follow
// (float64 because a timestamp counted from the start of a run outgrows float32's 24-bit mantissa
// within hours). The blob's length alone says whether seconds are present.
//
// float32 keeps about seven significant digits — sub-millimetre in a 20 m arena — and halves the
// storage of double. Values that are exactly representable as float32 round-trip exactly.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "engine/common/status.h"
#include "engine/features/temporal_features.h"

namespace comot {

inline constexpr std::size_t kBytesPerRobotFrame = 16;
inline constexpr std::size_t kBytesPerFrameSeconds = 8;

struct DecodedFrames {
  std::vector<SwarmFrame> frames;
  std::vector<double> seconds;  // empty, or one per frame
};

// Every frame must hold the same, non-zero number of robots with finite values that fit float32;
// `seconds` is empty or has one finite value per frame.
Result<std::vector<std::uint8_t>> EncodeFrames(const std::vector<SwarmFrame>& frames,
                                               std::span<const double> seconds = {});

// Checks that `blob` is a window of `robots` × `frames` in the layout above and that every value in it
// is finite; messages name the field and, for a bad value, the frame and robot.
Status ValidateFramesBlob(std::span<const std::uint8_t> blob, int robots, int frames);

Result<DecodedFrames> DecodeFrames(std::span<const std::uint8_t> blob, int robots, int frames);

}  // namespace comot
