// TelemetryWindowInput: one window of robot telemetry as a front end hands it to the core, and the
// checks every window passes before anything is stored. The checks are pure (no store access) so a
// batch can be judged window by window before its one transaction, and so the same frame rules apply
// wherever robot frames enter the server: uploaded windows, a gateway's finished run, the recent
// frames of a Tune request.
//
// Limits: a window holds 1–4096 frames of 1–64 robots and at most 4 MiB stored (16 bytes per robot
// and 8 per frame: 4096 frames of up to 63 robots, 4064 of 64), so one request can never hold a
// request thread or the store's lock for long; longer recordings are several windows. 4096 frames is
// also the longest run a gateway may report (a RunJob's ticks, server/core/job_runner.cc): 17 minutes
// of a Sphero's 0.25 s ticks, 7 of a Pioneer's 0.1 s.
// Every frame must hold exactly the platform's agent_count robots — a window of fewer robots would be
// featurised as a different swarm (neighbour counts, centroids) and silently bias the library, so it
// is rejected rather than padded or accepted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/status.h"
#include "engine/platform/platform_description.h"
#include "engine/platform/swarm_platform.h"

namespace comot {

inline constexpr int kMaxWindowFrames = 4096;
inline constexpr int kMaxWindowRobots = 64;
inline constexpr std::size_t kMaxWindowBytes = std::size_t{4} << 20;  // as stored

struct TelemetryWindowInput {
  std::string gateway_id;     // the sender; with `sequence` it identifies the window (retries reuse both)
  std::int64_t sequence = 0;  // ≥ 1, per gateway
  std::string platform;
  // The configuration the robots ran: exactly one of a stored behaviour of the same platform, or its
  // 11 parameters (the core files the window under the platform's behaviour with exactly these
  // parameters, creating one with origin "telemetry" when there is none).
  std::optional<std::int64_t> behaviour_id;
  std::optional<SwarmParams> params;
  // "random", "collective" or "unlabelled" (= absent). Labels a behaviour the window creates; an
  // existing behaviour keeps its own label.
  std::optional<std::string> label;
  double tick_seconds = 0.0;            // control period; 0 means the platform's
  std::vector<TrajectoryFrame> frames;  // time order; headings are ignored
};

// Frames of `platform`: 1–4096 of them, each with agent_count robots (x, y, vx, vy of equal length),
// every value and timestamp finite and within float32 range, at most 4 MiB stored. `field` names
// them in messages ("frames[3].robots[1].vx is not a finite number").
Status ValidateFrames(std::span<const TrajectoryFrame> frames, const PlatformDescription& platform,
                      std::string_view field = "frames");

// Everything about a window that can be checked without the store; INVALID_ARGUMENT names the field.
Status ValidateWindowInput(const TelemetryWindowInput& window, const PlatformDescription& platform);

}  // namespace comot
