#include "server/core/library_tuner.h"

#include "engine/common/rng.h"
#include "engine/platform/trajectory_features.h"
#include "engine/transfer/robot_recognition.h"
#include "engine/transfer/robot_tuning.h"
#include "engine/tuning/comot_policy.h"
#include "server/core/telemetry_window.h"

namespace comot {

Result<TuneOutcome> LibraryTuner::Tune(const TuneRequest& request) {
  Result<PlatformDescription> platform = platforms_.Description(request.platform);
  if (!platform.ok()) return platform.status();
  COMOT_RETURN_IF_ERROR(WithContext("current_params: ", Validate(*platform, request.current_params)));
  if (request.budget < 1 || request.budget > kMaxTuneBudget) {
    return Status::InvalidArgument("budget must be within [1, " + std::to_string(kMaxTuneBudget) + "], got " +
                                   std::to_string(request.budget));
  }
  Result<TunerKind> kind = ParseTunerName(request.tuner);
  if (!kind.ok()) return WithContext("tuner: ", kind.status());
  if (!request.recent_frames.empty()) {
    COMOT_RETURN_IF_ERROR(ValidateFrames(request.recent_frames, *platform, "recent_frames"));
  }
  Result<int> version = LibraryVersionFor(request);
  if (!version.ok()) return version.status();
  Result<std::shared_ptr<const TransferLibrary>> library = cache_.Get(request.platform, *version);
  if (!library.ok()) return library.status();

  TuneOutcome outcome;
  if (!request.recent_frames.empty()) {
    const std::vector<double> rows = TrajectoryFeatures(Trajectory{request.recent_frames}, request.current_params);
    outcome.recent_structured_fraction = RobotStructuredFraction(rows, artefacts_.knowledge_base, library->get());
  }
  // A stream of its own for a baseline's draws, apart from the boid swarm's placement.
  const std::unique_ptr<Tuner> tuner = MakeTuner(*kind, artefacts_.policy, Rng::Derive(request.seed, 1).Next(),
                                                 outcome.recent_structured_fraction);
  BoidSpaceTuning spec;
  spec.budget = request.budget;
  const RobotTuning tuned = TuneRobot(library->get(), *platform, request.current_params, *tuner,
                                      artefacts_.knowledge_base, spec, request.seed);
  outcome.tuner = tuner->name();
  outcome.robot_params = tuned.robot_chosen;
  outcome.boid_params = tuned.boid_chosen;
  outcome.boid_start_params = tuned.boid_start;
  for (const TuneStep& step : tuned.boid_trace) outcome.reward_trace.push_back(step.reward);
  outcome.steps = static_cast<int>(tuned.boid_trace.size());
  outcome.library_version = *version;
  outcome.seconds = tuned.seconds;
  observer_.OnTune(outcome.seconds, outcome.steps);
  return outcome;
}

Status NoActiveLibrary(std::string_view platform) {
  return Status::FailedPrecondition("platform " + std::string(platform) +
                                    " has no active library version to tune through: rebuild one (a platform's first "
                                    "version becomes active), grow one, or activate a stored version (SetActiveVersion; "
                                    "comotctl server library rollback VERSION)");
}

Result<int> LibraryTuner::LibraryVersionFor(const TuneRequest& request) {
  if (request.library_version) return *request.library_version;
  Result<std::optional<int>> active = store_.ActiveVersion(request.platform);
  if (!active.ok()) return active.status();
  if (!active->has_value()) {
    return NoActiveLibrary(request.platform);
  }
  return **active;
}

}  // namespace comot
