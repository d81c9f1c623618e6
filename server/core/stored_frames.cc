#include "server/core/stored_frames.h"

#include "storage/frames_codec.h"

namespace comot {

Result<std::vector<std::uint8_t>> EncodeTrajectoryFrames(std::span<const TrajectoryFrame> frames) {
  std::vector<SwarmFrame> swarm;
  std::vector<double> seconds;
  swarm.reserve(frames.size());
  seconds.reserve(frames.size());
  for (const TrajectoryFrame& frame : frames) {
    swarm.push_back(frame.swarm);
    seconds.push_back(frame.seconds);
  }
  return EncodeFrames(swarm, seconds);
}

Result<Trajectory> DecodeWindowTrajectory(const TelemetryWindow& window) {
  Result<DecodedFrames> decoded = DecodeFrames(window.frames_blob, window.robots, window.frames);
  if (!decoded.ok()) return decoded.status();
  Trajectory trajectory;
  trajectory.frames.resize(decoded->frames.size());
  for (size_t f = 0; f < decoded->frames.size(); ++f) {
    trajectory.frames[f].swarm = std::move(decoded->frames[f]);
    // Windows stored without timestamps are spaced by their tick.
    trajectory.frames[f].seconds =
        decoded->seconds.empty() ? static_cast<double>(f) * window.tick_seconds : decoded->seconds[f];
  }
  return trajectory;
}

}  // namespace comot
