#include "server/live_tuning.h"

#include <chrono>
#include <cmath>

#include "engine/platform/trajectory_features.h"
#include "engine/recognition/knowledge_base.h"
#include "engine/transfer/robot_recognition.h"
#include "engine/tuning/comot_policy.h"
#include "server/core/library_tuner.h"
#include "server/core/telemetry_window.h"
#include "storage/status_context.h"

namespace comot::server {
namespace {

Status ValidateStart(const LiveTuningStart& start, const PlatformDescription& platform) {
  COMOT_RETURN_IF_ERROR(WithContext("current_params: ", Validate(platform, start.current_params)));
  if (start.max_steps < 1 || start.max_steps > kMaxLiveSteps) {
    return Status::InvalidArgument("max_steps must be within [1, " + std::to_string(kMaxLiveSteps) + "], got " +
                                   std::to_string(start.max_steps));
  }
  if (!std::isfinite(start.target_reward) || std::fabs(start.target_reward) > 5.0) {
    return Status::InvalidArgument("target_reward must be within [-5, 5]");
  }
  return Status::Ok();
}

// The requested version, or the active one; a platform without a library cannot be tuned yet.
Result<LibraryVersionDetail> LibraryFor(ServiceCore& core, const LiveTuningStart& start) {
  if (start.library_version) return core.libraries().GetLibraryVersion(start.platform, start.library_version);
  Result<PlatformInfo> platform = core.platforms().GetPlatform(start.platform);
  if (!platform.ok()) return platform.status();
  if (!platform->active_version) {
    return NoActiveLibrary(start.platform);
  }
  return core.libraries().GetLibraryVersion(start.platform, platform->active_version);
}

}  // namespace

Result<LiveTuningResult> RunLiveTuning(ServiceCore& core, const LiveTuningStart& start, LiveTuningClient& client,
                                       CoreObserver& observer) {
  const auto started = std::chrono::steady_clock::now();
  Result<PlatformDescription> platform = core.platforms().Description(start.platform);
  if (!platform.ok()) return platform.status();
  COMOT_RETURN_IF_ERROR(ValidateStart(start, *platform));
  Result<LibraryVersionDetail> library_version = LibraryFor(core, start);
  if (!library_version.ok()) return library_version.status();
  const TransferLibrary& library = *library_version->library;
  const KnowledgeBase& kb = core.artefacts().knowledge_base;
  const PlatformDescription boids = BoidPlatform();

  LiveTuningResult result;
  result.library_version = library_version->info.record.version;
  Status failure;
  bool ended = false;  // converged, or the client has gone
  double best_reward = -INFINITY;
  double last_fraction = 0.0;
  std::optional<double> last_reward;
  // Once the session has ended the tuner still asks for the rest of its budget; those answers come
  // from memory, without the robots, and are not part of the result.
  const ConfigurationEvaluator robots = [&](const SwarmParams& boid_params) -> double {
    if (ended) return last_fraction;
    LiveProposal proposal{result.steps + 1, library.ConfigToRobot(boid_params, *platform), boid_params,
                          kTicksPerLiveWindow * platform->tick_seconds, last_reward};
    if (!client.Propose(proposal)) {
      failure = Status::Cancelled("the client went away before step " + std::to_string(proposal.step));
      ended = true;
      return last_fraction;
    }
    Result<std::vector<TrajectoryFrame>> frames = client.Observe(proposal.step);
    Status valid = frames.ok() ? ValidateFrames(*frames, *platform, "observation.frames") : frames.status();
    if (!valid.ok()) {
      failure = valid;
      ended = true;
      return last_fraction;
    }
    const std::vector<double> rows = TrajectoryFeatures(Trajectory{std::move(*frames)}, proposal.robot_params);
    last_fraction = RobotStructuredFraction(rows, kb, &library);
    const double reward = Reward(last_fraction);
    last_reward = reward;
    result.reward_trace.push_back(reward);
    result.steps = proposal.step;
    if (reward > best_reward) {
      best_reward = reward;
      result.robot_params = proposal.robot_params;
      result.boid_params = boid_params;
    }
    if (reward >= start.target_reward) {
      result.converged = true;
      ended = true;
    }
    return last_fraction;
  };
  ComotTuner tuner(core.artefacts().policy);
  tuner.Tune(library.ConfigToBoids(start.current_params, boids), boids, start.max_steps, robots);
  if (!failure.ok()) return failure;
  observer.OnTune(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), result.steps);
  return result;
}

}  // namespace comot::server
