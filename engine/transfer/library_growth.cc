#include "engine/transfer/library_growth.h"

#include "engine/common/rng.h"
#include "engine/platform/trajectory_features.h"
#include "engine/transfer/robot_recognition.h"

namespace comot {

Result<RobotBehaviour> RecordBehaviour(const RunOnPlatform& run, std::string name, const SwarmParams& params,
                                       bool collective, int ticks) {
  Result<Trajectory> trajectory = run(params, ticks);
  if (!trajectory.ok()) return trajectory.status();
  if (trajectory->frames.empty()) return Status::FailedPrecondition("behaviour '" + name + "': the run reported no frames");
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

Result<GrowthResult> GrowLibrary(const SourceStatistics& source, RobotDataset initial, const PlatformDescription& robot,
                                 const RunNamedBehaviour& run, const TunerFactory& make_tuner, const KnowledgeBase& kb,
                                 const GrowthSpec& spec, const StoreIteration& store) {
  std::vector<size_t> random;
  for (size_t i = 0; i < initial.behaviours.size(); ++i) {
    if (!initial.behaviours[i].collective) random.push_back(i);
  }
  if (random.empty()) return Status::FailedPrecondition("library growth needs at least one random behaviour");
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
  while (result.data.collective_count() < result.data.random_count() && result.iterations < spec.max_iterations) {
    GrowthIteration it;
    it.iteration = result.iterations + 1;
    const RobotBehaviour& from = result.data.behaviours[random[static_cast<size_t>(result.iterations) % random.size()]];
    it.tuned_from = from.name;
    const std::unique_ptr<Tuner> tuner = make_tuner(Rng::Derive(spec.seed, 2 * it.iteration).Next());
    it.tuning = TuneRobot(&*library, robot, from.params, *tuner, kb, spec.tuning,
                          Rng::Derive(spec.seed, 2 * it.iteration + 1).Next());
    const std::string name = "tuned:" + from.name + "#" + std::to_string(it.iteration);
    const RunOnPlatform run_tuned = [&](const SwarmParams& params, int ticks) { return run(name, params, ticks); };
    Result<RobotBehaviour> tuned =
        RecordBehaviour(run_tuned, name, it.tuning.robot_chosen, /*collective=*/true, spec.ticks_per_behaviour);
    if (!tuned.ok()) return tuned.status();
    it.tuned_structured_fraction = RobotStructuredFraction(tuned->raw_rows, kb, &*library);
    result.data.behaviours.push_back(std::move(*tuned));
    library = BuildLibrary(source, result.data, robot, spec.library, spec.tuning.boids);
    if (!library.ok()) return library.status();
    it.library = *library;
    ++result.iterations;
    COMOT_RETURN_IF_ERROR(store(it, result.data));
  }
  result.library = std::move(*library);
  result.balanced = result.data.collective_count() >= result.data.random_count();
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
