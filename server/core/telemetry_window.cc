#include "server/core/telemetry_window.h"

#include <cmath>
#include <limits>

#include "storage/frames_codec.h"
#include "storage/records.h"
#include "storage/validation.h"

namespace comot {
namespace {

bool Storable(double value) { return std::isfinite(value) && std::fabs(value) <= std::numeric_limits<float>::max(); }

std::string Indexed(std::string_view field, size_t index) {
  return std::string(field) + "[" + std::to_string(index) + "]";
}

Status ValidateFrame(const TrajectoryFrame& frame, const std::string& where, const PlatformDescription& platform) {
  const SwarmFrame& s = frame.swarm;
  const size_t robots = s.x.size();
  if (s.y.size() != robots || s.vx.size() != robots || s.vy.size() != robots) {
    return Status::InvalidArgument(where + " has x, y, vx, vy of different lengths (" + std::to_string(robots) + ", " +
                                   std::to_string(s.y.size()) + ", " + std::to_string(s.vx.size()) + ", " +
                                   std::to_string(s.vy.size()) + ")");
  }
  if (robots > static_cast<size_t>(kMaxWindowRobots)) {
    return Status::InvalidArgument(where + " has " + std::to_string(robots) + " robots, more than the " +
                                   std::to_string(kMaxWindowRobots) + " a window may hold");
  }
  if (robots != static_cast<size_t>(platform.agent_count)) {
    return Status::InvalidArgument(where + ".robots has " + std::to_string(robots) + " entries, platform " +
                                   platform.name + " has " + std::to_string(platform.agent_count) + " agents");
  }
  if (!Storable(frame.seconds)) return Status::InvalidArgument(where + ".seconds is not a finite number");
  for (size_t r = 0; r < robots; ++r) {
    const std::pair<const char*, double> values[] = {{"x", s.x[r]}, {"y", s.y[r]}, {"vx", s.vx[r]}, {"vy", s.vy[r]}};
    for (const auto& [name, value] : values) {
      if (!Storable(value)) {
        return Status::InvalidArgument(Indexed(where + ".robots", r) + "." + name +
                                       " is not a finite number within float32 range");
      }
    }
  }
  return Status::Ok();
}

}  // namespace

Status ValidateFrames(std::span<const TrajectoryFrame> frames, const PlatformDescription& platform,
                      std::string_view field) {
  if (frames.empty()) return Status::InvalidArgument(std::string(field) + " must hold at least one frame");
  if (frames.size() > static_cast<size_t>(kMaxWindowFrames)) {
    return Status::InvalidArgument(std::string(field) + " has " + std::to_string(frames.size()) +
                                   " frames, more than the " + std::to_string(kMaxWindowFrames) + " a window may hold");
  }
  for (size_t f = 0; f < frames.size(); ++f) {
    COMOT_RETURN_IF_ERROR(ValidateFrame(frames[f], Indexed(field, f), platform));
  }
  const size_t bytes =
      frames.size() * (kBytesPerRobotFrame * static_cast<size_t>(platform.agent_count) + kBytesPerFrameSeconds);
  if (bytes > kMaxWindowBytes) {
    return Status::InvalidArgument(std::string(field) + " would take " + std::to_string(bytes) +
                                   " bytes stored, more than the 4 MiB a window may hold");
  }
  return Status::Ok();
}

Status ValidateWindowInput(const TelemetryWindowInput& window, const PlatformDescription& platform) {
  COMOT_RETURN_IF_ERROR(ValidateIdentifier("gateway_id", window.gateway_id));
  if (window.sequence < 1) {
    return Status::InvalidArgument("sequence must be at least 1 (a sender numbers its windows 1, 2, …), got " +
                                   std::to_string(window.sequence));
  }
  if (window.behaviour_id.has_value() == window.params.has_value()) {
    return Status::InvalidArgument(window.params ? "give behaviour_id or params, not both"
                                                 : "behaviour_id or params must name the behaviour the robots ran");
  }
  if (window.params) COMOT_RETURN_IF_ERROR(WithContext("params: ", Validate(platform, *window.params)));
  if (window.label) COMOT_RETURN_IF_ERROR(ValidateOneOf("label", *window.label, kBehaviourLabels));
  if (window.tick_seconds != 0.0 && !(std::isfinite(window.tick_seconds) && window.tick_seconds > 0.0)) {
    return Status::InvalidArgument("tick_seconds must be positive and finite (or 0 for the platform's)");
  }
  return ValidateFrames(window.frames, platform);
}

}  // namespace comot
