#include "engine/transfer/library_growth.h"

#include <optional>

#include "engine/common/rng.h"
#include "engine/platform/param_sampling.h"
#include "engine/platform/trajectory_features.h"
#include "engine/recognition/ground_truth.h"
#include "engine/transfer/robot_recognition.h"

namespace comot {

namespace {

// A run that reported nothing cannot be a behaviour.
Status CheckReported(const Result<Trajectory>& trajectory, const std::string& name) {
  if (!trajectory.ok()) return trajectory.status();
  if (trajectory->frames.empty()) return Status::FailedPrecondition("behaviour '" + name + "': the run reported no frames");
  return Status::Ok();
}

}  // namespace

Result<RobotBehaviour> RecordBehaviour(const RunOnPlatform& run, std::string name, const SwarmParams& params,
                                       bool collective, int ticks) {
  Result<Trajectory> trajectory = run(params, ticks);
  COMOT_RETURN_IF_ERROR(CheckReported(trajectory, name));
  return RobotBehaviour{std::move(name), collective, params, TrajectoryFeatures(*trajectory, params)};
}

Result<RobotDataset> RecordPresets(const std::vector<Preset>& presets, const RunOnPlatform& run, int ticks) {
  RobotDataset data;
  for (const Preset& p : presets) {
    Result<RobotBehaviour> b = RecordBehaviour(run, p.name, p.params, p.intent == "collective", ticks);
    if (!b.ok()) return b.status();
    data.behaviours.push_back(std::move(*b));
  }
  return data;
}

std::string_view GrowthVerificationName(GrowthVerification verification) {
  return verification == GrowthVerification::kGroundTruth ? "ground_truth" : "none";
}

std::optional<GrowthVerification> GrowthVerificationFromName(std::string_view name) {
  for (GrowthVerification v : {GrowthVerification::kGroundTruth, GrowthVerification::kNone}) {
    if (GrowthVerificationName(v) == name) return v;
  }
  return std::nullopt;
}

std::string_view GrowthStopName(GrowthStop stop) {
  switch (stop) {
    case GrowthStop::kBalanced: return "balanced";
    case GrowthStop::kRejections: return "rejections";
    case GrowthStop::kIterationCap: break;
  }
  return "iteration cap";
}

Result<GrowthResult> GrowLibrary(const SourceStatistics& source, RobotDataset initial, const PlatformDescription& robot,
                                 const RunNamedBehaviour& run, const TunerFactory& make_tuner, const KnowledgeBase& kb,
                                 const GrowthSpec& spec, const StoreIteration& store) {
  std::vector<size_t> random;
  for (size_t i = 0; i < initial.behaviours.size(); ++i) {
    if (!initial.behaviours[i].collective) random.push_back(i);
  }
  if (random.empty()) return Status::FailedPrecondition("library growth needs at least one random behaviour");
  std::optional<GroundTruth> judge;
  if (spec.verification == GrowthVerification::kGroundTruth) {
    Result<GroundTruth> made = GroundTruth::For(robot);
    if (!made.ok()) {
      return Status::FailedPrecondition("verified growth needs the ground truth: " + made.status().message());
    }
    judge = std::move(*made);
  }
  GrowthResult result;
  result.data = std::move(initial);
  Result<TransferLibrary> library = BuildLibrary(source, result.data, robot, spec.library, spec.tuning.boids);
  if (!library.ok()) return library.status();
  COMOT_RETURN_IF_ERROR(CheckCompatible(kb, &*library));
  {
    GrowthIteration first;
    first.library = *library;
    COMOT_RETURN_IF_ERROR(store(first, result.data));
  }
  Rng exploration(Rng::Derive(spec.seed, 0).Next());
  int tuned_random = 0, rejections_in_a_row = 0;
  auto balanced = [&] { return result.data.collective_count() >= result.data.random_count(); };
  while (!balanced() && result.iterations < spec.max_iterations &&
         !(judge && spec.max_rejections_in_a_row > 0 && rejections_in_a_row >= spec.max_rejections_in_a_row)) {
    GrowthIteration it;
    it.iteration = result.iterations + 1;
    it.explored = spec.explore_every > 0 && it.iteration % spec.explore_every == 0;
    SwarmParams start;
    if (it.explored) {
      it.tuned_from = "uniform draw";
      start = SampleUniform(robot, exploration);
    } else {
      const RobotBehaviour& from = result.data.behaviours[random[static_cast<size_t>(tuned_random++) % random.size()]];
      it.tuned_from = from.name;
      start = from.params;
    }
    const std::unique_ptr<Tuner> tuner = make_tuner(Rng::Derive(spec.seed, 2 * it.iteration).Next());
    it.tuning = TuneRobot(&*library, robot, start, *tuner, kb, spec.tuning, Rng::Derive(spec.seed, 2 * it.iteration + 1).Next());
    const std::string name = "tuned:" + it.tuned_from + "#" + std::to_string(it.iteration);
    Result<Trajectory> trajectory = run(name, it.tuning.robot_chosen, spec.ticks_per_behaviour);
    COMOT_RETURN_IF_ERROR(CheckReported(trajectory, name));
    if (judge) {
      const BehaviourVerdict verdict = judge->JudgeBehaviour(*trajectory);
      it.ground_truth_share = verdict.collective_share();
      it.added_as_collective = verdict.collective;
    } else {
      it.added_as_collective = true;  // the paper's loop: tuned means collective
    }
    RobotBehaviour tuned{name, it.added_as_collective, it.tuning.robot_chosen,
                         TrajectoryFeatures(*trajectory, it.tuning.robot_chosen)};
    it.tuned_structured_fraction = RobotStructuredFraction(tuned.raw_rows, kb, &*library);
    if (!it.added_as_collective) random.push_back(result.data.behaviours.size());  // tuned again later
    result.data.behaviours.push_back(std::move(tuned));
    rejections_in_a_row = it.added_as_collective ? 0 : rejections_in_a_row + 1;
    result.rejected += it.added_as_collective ? 0 : 1;
    library = BuildLibrary(source, result.data, robot, spec.library, spec.tuning.boids);
    if (!library.ok()) return library.status();
    it.library = *library;
    ++result.iterations;
    COMOT_RETURN_IF_ERROR(store(it, result.data));
  }
  result.library = std::move(*library);
  result.balanced = balanced();
  result.stop = result.balanced                    ? GrowthStop::kBalanced
                : result.iterations < spec.max_iterations ? GrowthStop::kRejections
                                                          : GrowthStop::kIterationCap;
  return result;
}

Result<GrowthResult> GrowLibrary(const SourceStatistics& source, RobotDataset initial, const PlatformDescription& robot,
                                 const RunOnPlatform& run, const TunerFactory& make_tuner, const KnowledgeBase& kb,
                                 const GrowthSpec& spec, const StoreIteration& store) {
  const RunNamedBehaviour unnamed = [&](const std::string&, const SwarmParams& params, int ticks) {
    return run(params, ticks);
  };
  return GrowLibrary(source, std::move(initial), robot, unnamed, make_tuner, kb, spec, store);
}

}  // namespace comot
