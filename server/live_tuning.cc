#include "server/live_tuning.h"

#include <chrono>
#include <cmath>

#include "engine/tuning/comot_policy.h"
#include "server/core/library_tuner.h"
#include "server/core/telemetry_window.h"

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

Result<LiveSession> RunLiveTuning(ServiceCore& core, const LiveTuningStart& start, LiveTuningClient& client,
                                  CoreObserver& observer) {
  const auto started = std::chrono::steady_clock::now();
  Result<PlatformDescription> platform = core.platforms().Description(start.platform);
  if (!platform.ok()) return platform.status();
  COMOT_RETURN_IF_ERROR(ValidateStart(start, *platform));
  Result<LibraryVersionDetail> library_version = LibraryFor(core, start);
  if (!library_version.ok()) return library_version.status();
  const ObserveRobots robots = [&](const LiveProposal& proposal) -> Result<Trajectory> {
    if (!client.Propose(proposal)) {
      return Status::Cancelled("the client went away before step " + std::to_string(proposal.step));
    }
    Result<std::vector<TrajectoryFrame>> frames = client.Observe(proposal.step);
    if (!frames.ok()) return frames.status();
    COMOT_RETURN_IF_ERROR(ValidateFrames(*frames, *platform, "observation.frames"));
    return Trajectory{std::move(*frames)};
  };
  ComotTuner tuner(core.artefacts().policy);
  Result<LiveTuningResult> tuned =
      TuneWithRobots(&*library_version->library, *platform, start.current_params, tuner, core.artefacts().knowledge_base,
                     start.max_steps, start.target_reward, robots);
  if (!tuned.ok()) return tuned.status();
  observer.OnTune(std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count(), tuned->steps);
  return LiveSession{std::move(*tuned), library_version->info.record.version};
}

}  // namespace comot::server
