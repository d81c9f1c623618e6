#include "experiments/outcomes/outcome_experiment.h"

#include <cmath>

#include "engine/common/rng.h"
#include "engine/platform/param_sampling.h"
#include "engine/platform/trajectory_features.h"
#include "engine/recognition/ground_truth.h"
#include "engine/transfer/live_robot_tuning.h"
#include "engine/transfer/robot_tuning.h"
#include "experiments/simulation.h"

namespace comot::experiments {
namespace {

constexpr int kWindowTicks = GroundTruth::kTicksPerWindow;

// Independent random streams of one seed; every method sees the same recordings, placements and
// boid swarms for the same start, so methods are compared on paired runs.
enum class Stream : uint64_t { kLibraryRecordings = 1, kGrowth, kStarts, kTuning, kEpisodes, kFresh, kLive };

uint64_t StreamSeed(uint64_t seed, Stream stream, uint64_t index = 0) {
  return experiments::StreamSeed(seed, static_cast<uint64_t>(stream), index);
}

// A run kept for judging the libraries: its feature rows and the ground truth's verdict on each of
// its windows (none for the transient's).
struct FreshRun {
  std::vector<double> rows;
  std::vector<std::optional<bool>> window_truth;
};

struct Judged {
  JudgedRun run;
  FreshRun fresh;
};

Judged JudgeEpisode(const Trajectory& trajectory, const SwarmParams& params, GroundTruth& judge,
                    const KnowledgeBase& kb, const TransferLibrary* library, int robots) {
  Judged out;
  out.run.params = params;
  const BehaviourVerdict verdict = judge.JudgeBehaviour(trajectory);
  out.run.ground_truth_share = verdict.collective_share();
  out.run.collective = verdict.collective;
  out.run.contact_share = verdict.mean.contact_share;
  out.run.polarisation = verdict.mean.polarisation;
  out.fresh.rows = TrajectoryFeatures(trajectory, params);
  const size_t rows_per_window = static_cast<size_t>(robots) * kWindowTicks;
  for (double f : RobotWindowFractions(out.fresh.rows, rows_per_window, kb, library)) out.run.library_reward += Reward(f);
  out.fresh.window_truth.assign(verdict.first_window, std::nullopt);
  for (const WindowVerdict& w : verdict.windows) out.fresh.window_truth.push_back(w.collective);
  return out;
}

// ½ (true-positive rate + true-negative rate) of the library's window verdicts (f ≥ ½) against the
// ground truth; the rate of the one class present when the other is absent.
double BalancedAccuracy(const std::vector<FreshRun>& runs, const KnowledgeBase& kb, const TransferLibrary* library,
                        int robots, int* windows) {
  double tp = 0, fn = 0, tn = 0, fp = 0;
  const size_t rows_per_window = static_cast<size_t>(robots) * kWindowTicks;
  for (const FreshRun& run : runs) {
    const std::vector<double> fractions = RobotWindowFractions(run.rows, rows_per_window, kb, library);
    for (size_t w = 0; w < fractions.size() && w < run.window_truth.size(); ++w) {
      if (!run.window_truth[w]) continue;
      const bool said = fractions[w] >= 0.5;
      if (*run.window_truth[w]) (said ? tp : fn) += 1;
      else (said ? fp : tn) += 1;
    }
  }
  *windows = static_cast<int>(tp + fn + tn + fp);
  const bool positives = tp + fn > 0, negatives = tn + fp > 0;
  if (positives && negatives) return 0.5 * (tp / (tp + fn) + tn / (tn + fp));
  if (positives) return tp / (tp + fn);
  return negatives ? tn / (tn + fp) : 0.0;
}

Result<std::optional<TransferLibrary>> MethodLibrary(const OutcomeMethod& method, const OutcomeSpec& spec,
                                                     const OutcomeInputs& in, const std::shared_ptr<SwarmPlatform>& platform,
                                                     uint64_t seed,
                                                     std::optional<GrowthSummary>* growth) {
  if (method.extraction == Extraction::kNone) return std::optional<TransferLibrary>();
  const PlatformDescription& robot = platform->description();
  LibraryOptions options;
  options.configuration = method.configuration;
  const int record_ticks = TicksFor(robot, spec.record_seconds);
  const RunOnPlatform recordings = FreshPlacements(platform, StreamSeed(seed, Stream::kLibraryRecordings));
  if (method.extraction == Extraction::kOneShot) {
    Result<RobotDataset> data = RecordPresets(in.presets, recordings, record_ticks);
    if (!data.ok()) return data.status();
    Result<TransferLibrary> library = BuildLibrary(in.source, *data, robot, options);
    if (!library.ok()) return library.status();
    return std::optional<TransferLibrary>(std::move(*library));
  }
  std::vector<Preset> random;
  for (const Preset& p : in.presets) {
    if (p.intent != "collective") random.push_back(p);
  }
  Result<RobotDataset> initial = RecordPresets(random, recordings, record_ticks);
  if (!initial.ok()) return initial.status();
  GrowthSpec grow;
  grow.library = options;
  grow.tuning.budget = spec.tune_budget;
  grow.ticks_per_behaviour = TicksFor(robot, spec.growth_run_seconds);
  grow.max_iterations = spec.max_growth_iterations;
  grow.seed = StreamSeed(seed, Stream::kGrowth);
  grow.verification = method.verification;
  if (method.verification == GrowthVerification::kNone) grow.explore_every = 0;  // the paper's loop
  const TunerFactory comot = [&](uint64_t) { return std::make_unique<ComotTuner>(in.policy); };
  Result<GrowthResult> grown =
      GrowLibrary(in.source, std::move(*initial), robot, FreshPlacements(platform, StreamSeed(seed, Stream::kGrowth, 1)), comot,
                  in.kb, grow, [](const GrowthIteration&, const RobotDataset&) { return Status::Ok(); });
  if (!grown.ok()) return grown.status();
  *growth = GrowthSummary{grown->iterations, grown->rejected, grown->balanced, grown->stop};
  return std::optional<TransferLibrary>(std::move(grown->library));
}

// A live session on the running swarm: the robots run their start configuration through the
// transient, as robots that were already moving; then every proposal continues the same swarm for
// one window. The answer's episode is left to the caller.
Result<LiveRun> LiveSession(SwarmPlatform& platform, const SwarmParams& start, const TransferLibrary* library,
                         const OutcomeSpec& spec, const OutcomeInputs& in, GroundTruth& judge, uint64_t placement) {
  const PlatformDescription& robot = platform.description();
  platform.Reset(placement);
  platform.Run(start, TicksFor(robot, judge.criteria().transient_seconds));
  LiveRun live;
  const ObserveRobots observe = [&](const LiveProposal& proposal) -> Result<Trajectory> {
    Trajectory window = platform.Run(proposal.robot_params, kTicksPerLiveWindow);
    if (!live.windows_to_collective && judge.JudgeWindow(window.frames).collective) {
      live.windows_to_collective = proposal.step;
    }
    return window;
  };
  ComotTuner tuner(in.policy);
  Result<LiveTuningResult> tuned =
      TuneWithRobots(library, robot, start, tuner, in.kb, spec.live_steps, spec.live_target_reward, observe);
  if (!tuned.ok()) return tuned.status();
  live.steps = tuned->steps;
  live.converged = tuned->converged;
  live.result.params = tuned->robot_params;
  return live;
}

Status CheckSpec(const OutcomeSpec& spec, const PlatformDescription& robot, const GroundTruth& judge) {
  if (spec.methods.empty()) return Status::InvalidArgument("outcome experiment: no methods to compare");
  const double shortest = judge.ShortestJudgedRunSeconds(robot.tick_seconds);
  if (spec.episode_windows * kWindowTicks * robot.tick_seconds < shortest) {
    return Status::InvalidArgument("outcome experiment: an episode of " + std::to_string(spec.episode_windows) +
                                   " windows on " + robot.name + " ends before the ground truth judges a window");
  }
  if (spec.growth_run_seconds < shortest || spec.record_seconds < shortest) {
    return Status::InvalidArgument("outcome experiment: recordings and growth runs on " + robot.name +
                                   " must last at least " + std::to_string(shortest) + " s to be judged");
  }
  if (spec.uniform_starts < 0 || spec.tune_budget < 1 || spec.max_growth_iterations < 1 || spec.live_steps < 1) {
    return Status::InvalidArgument("outcome experiment: uniform_starts ≥ 0, tune_budget ≥ 1, "
                                   "max_growth_iterations ≥ 1 and live_steps ≥ 1 are needed");
  }
  return Status::Ok();
}

}  // namespace

std::vector<OutcomeMethod> DefaultOutcomeMethods() {
  using C = ConfigurationTransfer;
  using V = GrowthVerification;
  return {
      {"no library", Extraction::kNone, C::kGrounded, V::kNone},
      {"one-shot, algorithm1", Extraction::kOneShot, C::kAlgorithm1, V::kNone},
      {"iterative unverified, algorithm1", Extraction::kIterative, C::kAlgorithm1, V::kNone},
      {"one-shot, grounded", Extraction::kOneShot, C::kGrounded, V::kNone},
      {"iterative unverified, grounded", Extraction::kIterative, C::kGrounded, V::kNone},
      {"iterative verified, grounded", Extraction::kIterative, C::kGrounded, V::kGroundTruth},
  };
}

Result<SeedOutcome> RunOutcomeSeed(uint64_t seed, const OutcomeSpec& spec, const OutcomeInputs& in) {
  const std::shared_ptr<SwarmPlatform> platform = in.make_platform();
  const PlatformDescription robot = platform->description();
  Result<GroundTruth> made = GroundTruth::For(robot);
  if (!made.ok()) return made.status();
  GroundTruth judge = std::move(*made);
  COMOT_RETURN_IF_ERROR(CheckSpec(spec, robot, judge));
  const int robots = robot.agent_count;
  const int episode_ticks = spec.episode_windows * kWindowTicks;

  SeedOutcome out;
  out.platform = robot.name;
  out.seed = seed;

  // Starts: the random presets, then uniform draws within the bounds.
  std::vector<std::pair<std::string, SwarmParams>> starts;
  for (const Preset& p : in.presets) {
    if (p.intent != "collective") starts.emplace_back(p.name, p.params);
  }
  Rng draws(StreamSeed(seed, Stream::kStarts));
  for (int i = 1; i <= spec.uniform_starts; ++i) starts.emplace_back("uniform " + std::to_string(i), SampleUniform(robot, draws));

  std::vector<FreshRun> fresh;
  // Start s's episode (every method's from the same placement); `shared` keeps it for judging the
  // libraries.
  const auto episode = [&](size_t s, const SwarmParams& params, const TransferLibrary* library, bool shared = true) {
    platform->Reset(StreamSeed(seed, Stream::kEpisodes, s));
    Judged judged = JudgeEpisode(platform->Run(params, episode_ticks), params, judge, in.kb, library, robots);
    judged.run.start = starts[s].first;
    if (shared) fresh.push_back(std::move(judged.fresh));
    return judged.run;
  };
  for (size_t s = 0; s < starts.size(); ++s) out.untuned.push_back(episode(s, starts[s].second, nullptr));

  // Fresh recordings of every preset, labelled by the paper and by the ground truth.
  RobotDataset paper_labels, measured_labels;
  const RunOnPlatform fresh_recordings = FreshPlacements(platform, StreamSeed(seed, Stream::kFresh));
  for (const Preset& p : in.presets) {
    Result<Trajectory> recorded = fresh_recordings(p.params, TicksFor(robot, spec.record_seconds));
    if (!recorded.ok()) return recorded.status();
    const BehaviourVerdict verdict = judge.JudgeBehaviour(*recorded);
    out.presets.push_back({p.name, p.intent == "collective", verdict.collective, verdict.collective_share()});
    RobotBehaviour behaviour{p.name, p.intent == "collective", p.params, TrajectoryFeatures(*recorded, p.params)};
    paper_labels.behaviours.push_back(behaviour);
    behaviour.collective = verdict.collective;
    measured_labels.behaviours.push_back(std::move(behaviour));
  }

  std::vector<std::optional<TransferLibrary>> libraries;
  for (const OutcomeMethod& method : spec.methods) {
    MethodOutcome m;
    m.method = method;
    Result<std::optional<TransferLibrary>> library = MethodLibrary(method, spec, in, platform, seed, &m.growth);
    if (!library.ok()) return library.status();
    const TransferLibrary* lib = *library ? &**library : nullptr;
    for (size_t s = 0; s < starts.size(); ++s) {
      ComotTuner tuner(in.policy);
      BoidSpaceTuning tuning;
      tuning.budget = spec.tune_budget;
      const RobotTuning tuned =
          TuneRobot(lib, robot, starts[s].second, tuner, in.kb, tuning, StreamSeed(seed, Stream::kTuning, s));
      m.tuned.push_back(episode(s, tuned.robot_chosen, lib));
    }
    for (size_t s = 0; s < starts.size(); ++s) {
      Result<LiveRun> live = LiveSession(*platform, starts[s].second, lib, spec, in, judge, StreamSeed(seed, Stream::kLive, s));
      if (!live.ok()) return live.status();
      live->result = episode(s, live->result.params, lib, /*shared=*/false);
      m.live.push_back(std::move(*live));
    }
    m.recognition_vs_paper = EvaluateRecognition(paper_labels, in.kb, lib).behaviour_accuracy;
    m.recognition_vs_measured = EvaluateRecognition(measured_labels, in.kb, lib).behaviour_accuracy;
    out.methods.push_back(std::move(m));
    libraries.push_back(std::move(*library));
  }
  // Every library judges the same fresh runs: the untuned starts and every method's tuned runs.
  for (size_t i = 0; i < out.methods.size(); ++i) {
    const TransferLibrary* lib = libraries[i] ? &*libraries[i] : nullptr;
    out.methods[i].judge_balanced_accuracy = BalancedAccuracy(fresh, in.kb, lib, robots, &out.methods[i].judge_windows);
  }
  return out;
}

}  // namespace comot::experiments
