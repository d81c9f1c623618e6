// Frames between the core's form and the store's. The core speaks the engine's TrajectoryFrame
// (seconds since the run began, then per robot x, y, vx, vy in platform units) so a gateway's run,
// an uploaded window and a simulated Trajectory are one type; the store keeps them as the compact
// float32 blob of storage/frames_codec.h with per-frame seconds. Headings are not stored: the
// features are computed from velocities.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "engine/common/status.h"
#include "engine/platform/swarm_platform.h"
#include "storage/records.h"

namespace comot {

// The frames must already have passed ValidateFrames (server/core/telemetry_window.h).
Result<std::vector<std::uint8_t>> EncodeTrajectoryFrames(std::span<const TrajectoryFrame> frames);

// A stored window's frames as a trajectory (headings empty).
Result<Trajectory> DecodeWindowTrajectory(const TelemetryWindow& window);

}  // namespace comot
