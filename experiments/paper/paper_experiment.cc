#include "experiments/paper/paper_experiment.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "engine/common/rng.h"
#include "engine/platform/trajectory_features.h"
#include "engine/recognition/ground_truth.h"
#include "engine/transfer/library_growth.h"
#include "experiments/simulation.h"

namespace comot::experiments {
namespace {

constexpr int kTicksPerWindow = 10;

// Independent random streams of one seed. Every method sees the same placements and boid swarms
// for the same preset, so methods are compared on paired runs.
enum class Stream : uint64_t { kTraining = 1, kFresh, kGrowthRuns, kGrowthTuning, kTuning, kEpisode, kJudge };

uint64_t StreamSeed(uint64_t seed, Stream stream, uint64_t index = 0) {
  return experiments::StreamSeed(seed, static_cast<uint64_t>(stream), index);
}

// Runs as `run` does and hands each trajectory's ground-truth share of collective windows to
// `shares`, so the library-free verdict stands beside whatever a library makes of the run.
RunOnPlatform Judging(RunOnPlatform run, GroundTruth& truth, std::vector<double>* shares) {
  return [run = std::move(run), &truth, shares](const SwarmParams& params, int ticks) -> Result<Trajectory> {
    Result<Trajectory> trajectory = run(params, ticks);
    if (trajectory.ok()) shares->push_back(truth.JudgeBehaviour(*trajectory).collective_share());
    return trajectory;
  };
}

Result<RobotDataset> Record(const std::shared_ptr<SwarmPlatform>& platform, const std::vector<Preset>& presets,
                            uint64_t seed, double seconds, const std::function<RunOnPlatform(RunOnPlatform)>& wrap = {}) {
  const PlatformDescription& d = platform->description();
  RunOnPlatform run = FreshPlacements(platform, seed);
  if (wrap) run = wrap(std::move(run));
  return WithContext("recording the " + d.name + " presets: ", RecordPresets(presets, run, TicksFor(d, seconds)));
}

// Mean over ticks of |Σ v_i / |v_i|| / N: 1 when all robots head the same way, ≈ 1/√N for random
// headings. Rows are robots × ticks of the raw features (vx, vy in columns 2–3).
double Polarisation(const std::vector<double>& raw_rows, int robots) {
  const size_t per_tick = static_cast<size_t>(robots) * kRawFeatureCount;
  double sum = 0.0;
  size_t ticks = 0;
  for (size_t first = 0; per_tick > 0 && first + per_tick <= raw_rows.size(); first += per_tick, ++ticks) {
    double hx = 0.0, hy = 0.0;
    for (int r = 0; r < robots; ++r) {
      const double vx = raw_rows[first + static_cast<size_t>(r) * kRawFeatureCount + 2];
      const double vy = raw_rows[first + static_cast<size_t>(r) * kRawFeatureCount + 3];
      const double speed = std::hypot(vx, vy);
      if (speed > 0.0) hx += vx / speed, hy += vy / speed;
    }
    sum += std::hypot(hx, hy) / robots;
  }
  return ticks ? sum / static_cast<double>(ticks) : 0.0;
}

Trajectory FirstFrames(const Trajectory& t, int frames) {
  Trajectory head;
  head.frames.assign(t.frames.begin(), t.frames.begin() + std::min<ptrdiff_t>(frames, std::ssize(t.frames)));
  return head;
}

double CumulativeReward(const std::vector<double>& raw_rows, int robots, const KnowledgeBase& kb,
                        const TransferLibrary* judge) {
  double reward = 0.0;
  for (double f : RobotWindowFractions(raw_rows, static_cast<size_t>(robots) * kTicksPerWindow, kb, judge)) {
    reward += Reward(f);
  }
  return reward;
}

Result<DistributionSet> Untransferred(const RobotDataset& data) {
  return WithContext("summarising the robot rows: ", Summarise(FeatureRowTable(data, FeatureView::kRecognition)));
}

// The library's own rows mapped into boid space (Fig. 7's "updated target data").
Result<DistributionSet> Transferred(const RobotDataset& data, const TransferLibrary& lib) {
  FeatureTable rows = FeatureRowTable(data, lib.options.view);
  lib.FeaturesToBoids(rows.values.data(), rows.rows());
  return WithContext("summarising the transferred rows: ", Summarise(rows));
}

// The default options in `mode`: the libraries Fig. 6–7 compare.
LibraryOptions DefaultIn(TransferMode mode) {
  LibraryOptions o;
  o.transfer.mode = mode;
  return o;
}

// "one-shot robust": the panels differ only in extraction and mode.
std::string PanelName(const Method& m) { return ExtractionName(m.extraction) + " " + std::string(ModeName(m.options.transfer.mode)); }

// One seed's work on one platform.
class SeedRun {
 public:
  SeedRun(const std::string& platform, std::shared_ptr<SwarmPlatform> simulation, GroundTruth truth, uint64_t seed,
          const PaperSpec& spec, const PaperInputs& in, const TransferLibrary& judge, const StepDone& done)
      : platform_(std::move(simulation)),
        truth_(std::move(truth)),
        spec_(spec),
        in_(in),
        judge_(judge),
        done_(done) {
    result_.platform = platform;
    result_.presets = PresetsOf(in.presets, platform_->description().name);
    result_.description = platform_->description();
    result_.seed = seed;
    robots_ = result_.description.agent_count;
    episode_ticks_ = spec.windows * kTicksPerWindow;
    coverage_ticks_ = TicksFor(result_.description, spec.CoverageSeconds(platform));
  }

  Result<SeedResult> Run() {
    const PlatformDescription& d = result_.description;
    Result<RobotDataset> training =
        Record(platform_, result_.presets, StreamSeed(seed(), Stream::kTraining), spec_.record_seconds);
    if (!training.ok()) return training.status();
    done_("recorded the presets");
    COMOT_RETURN_IF_ERROR(BuildOneShot(*training));
    done_("built the one-shot libraries");
    std::map<std::string, RobotDataset> grown;
    for (const LibraryOptions& options : spec_.variants) {
      Result<RobotDataset> data = Grow(*training, options);
      if (!data.ok()) return data.status();
      grown.emplace(OptionsLabel(options), std::move(*data));
    }
    COMOT_RETURN_IF_ERROR(Recognise());
    done_("recognised fresh recordings");
    COMOT_RETURN_IF_ERROR(Distributions(*training, grown));
    const std::vector<Preset> random = PresetsOf(result_.presets, d.name, "random");
    for (size_t i = 0; i < random.size(); ++i) {
      Result<PresetTuning> tuned = TunePreset(random[i], i);
      if (!tuned.ok()) return tuned.status();
      result_.tuning.push_back(std::move(*tuned));
      done_("tuned " + random[i].name);
    }
    return std::move(result_);
  }

 private:
  uint64_t seed() const { return result_.seed; }

  bool HasVariant(const LibraryOptions& options) const {
    return std::any_of(spec_.variants.begin(), spec_.variants.end(),
                       [&](const LibraryOptions& v) { return OptionsLabel(v) == OptionsLabel(options); });
  }

  // The method's library; none for "no transfer". INVALID_ARGUMENT for a method whose options are
  // not among the spec's variants.
  Result<const TransferLibrary*> LibraryOf(const Method& m) const {
    if (m.extraction == Extraction::kNone) return static_cast<const TransferLibrary*>(nullptr);
    const std::vector<TransferLibrary>& libs = m.extraction == Extraction::kOneShot ? one_shot_ : iterative_;
    for (size_t v = 0; v < spec_.variants.size(); ++v) {
      if (OptionsLabel(spec_.variants[v]) == OptionsLabel(m.options)) return &libs[v];
    }
    return Status::InvalidArgument("paper: no library was built for " + m.Label() + ": its options are not a variant");
  }

  Status BuildOneShot(const RobotDataset& training) {
    for (const LibraryOptions& options : spec_.variants) {
      Result<TransferLibrary> library = BuildLibrary(in_.source, training, result_.description, options);
      if (!library.ok()) return WithContext("one-shot library: ", library.status());
      one_shot_.push_back(std::move(*library));
      result_.build_seconds.push_back(one_shot_.back().metrics.build_seconds);
    }
    result_.one_shot_robot_rows = one_shot_.empty() ? 0 : one_shot_.front().metrics.robot_rows;
    return Status::Ok();
  }

  // Fig. 4 from the random presets of `training`; returns the grown data.
  Result<RobotDataset> Grow(const RobotDataset& training, const LibraryOptions& options) {
    RobotDataset initial;
    for (const RobotBehaviour& b : training.behaviours) {
      if (!b.collective) initial.behaviours.push_back(b);
    }
    GrowthSpec g;
    g.library = options;
    g.ticks_per_behaviour = TicksFor(result_.description, spec_.record_seconds);
    g.seed = StreamSeed(seed(), Stream::kGrowthTuning);
    g.verification = GrowthVerification::kNone;  // the paper's loop (PaperDefaultOptions)
    g.explore_every = 0;
    GrowthRecord record{options, {}, false};
    const TunerFactory comot = [this](uint64_t) { return std::make_unique<ComotTuner>(in_.policy); };
    std::vector<double> shares;  // the ground truth's, per run: the tuned behaviours'
    const RunOnPlatform run = Judging(FreshPlacements(platform_, StreamSeed(seed(), Stream::kGrowthRuns)), truth_, &shares);
    Result<GrowthResult> grown = WithContext(
        "iterative library (" + OptionsLabel(options) + "): ",
        GrowLibrary(in_.source, std::move(initial), result_.description, run, comot, in_.kb, g,
                    [&](const GrowthIteration& it, const RobotDataset& data) {
                      result_.build_seconds.push_back(it.library.metrics.build_seconds);
                      if (it.iteration == 0) return Status::Ok();
                      result_.tune_seconds.push_back(it.tuning.seconds);
                      const RobotBehaviour& added = data.behaviours.back();
                      record.steps.push_back({it.tuned_from, it.tuning.boid_chosen[Param::kWa],
                                              it.tuning.robot_chosen[Param::kWa], it.tuned_structured_fraction,
                                              RobotStructuredFraction(added.raw_rows, in_.kb, &judge_),
                                              Polarisation(added.raw_rows, robots_), shares.back()});
                      return Status::Ok();
                    }));
    if (!grown.ok()) return grown.status();
    record.balanced = grown->balanced;
    result_.growth.push_back(std::move(record));
    iterative_.push_back(std::move(grown->library));
    done_("grew " + OptionsLabel(options));
    return std::move(grown->data);
  }

  // Table 3 on recordings the libraries never saw. Configuration transfer does not touch the
  // feature mapping, so one-shot libraries differing only in it recognise identically: one row.
  Status Recognise() {
    Result<RobotDataset> fresh =
        Record(platform_, result_.presets, StreamSeed(seed(), Stream::kFresh), spec_.record_seconds,
               [&](RunOnPlatform run) { return Judging(std::move(run), truth_, &result_.fresh_ground_truth); });
    if (!fresh.ok()) return fresh.status();
    std::vector<Method> methods = {Method{}};
    for (const LibraryOptions& o : spec_.variants) {
      if (o.configuration == ConfigurationTransfer::kAlgorithm1) methods.push_back({Extraction::kOneShot, o});
    }
    for (const LibraryOptions& o : spec_.variants) methods.push_back({Extraction::kIterative, o});
    for (const Method& m : methods) {
      Result<const TransferLibrary*> library = LibraryOf(m);
      if (!library.ok()) return library.status();
      result_.recognition.push_back({m, EvaluateRecognition(*fresh, in_.kb, *library)});
    }
    for (const RobotBehaviour& b : fresh->behaviours) result_.fresh_polarisation.push_back(Polarisation(b.raw_rows, robots_));
    return Status::Ok();
  }

  Status Distributions(const RobotDataset& training, const std::map<std::string, RobotDataset>& grown) {
    std::vector<DistributionPanel>& panels = result_.distributions;
    const auto add = [&](std::string name, Result<DistributionSet> set, bool drawn) {
      if (!set.ok()) return set.status();
      panels.push_back({std::move(name), std::move(*set), drawn});
      return Status::Ok();
    };
    COMOT_RETURN_IF_ERROR(add("boid source", Mix(in_.source.features.at(FeatureView::kRecognition), 0.5), true));
    COMOT_RETURN_IF_ERROR(add("robot presets", Untransferred(training), true));
    for (TransferMode mode : {TransferMode::kRobust, TransferMode::kPaper}) {
      const Method m{Extraction::kOneShot, DefaultIn(mode)};
      if (!HasVariant(m.options)) continue;
      Result<const TransferLibrary*> library = LibraryOf(m);
      if (!library.ok()) return library.status();
      COMOT_RETURN_IF_ERROR(add(PanelName(m), Transferred(training, **library), true));
    }
    for (TransferMode mode : {TransferMode::kRobust, TransferMode::kPaper}) {
      const Method m{Extraction::kIterative, DefaultIn(mode)};
      const auto data = grown.find(OptionsLabel(m.options));
      if (data == grown.end()) continue;
      Result<const TransferLibrary*> library = LibraryOf(m);
      if (!library.ok()) return library.status();
      COMOT_RETURN_IF_ERROR(add(PanelName(m) + ": its rows untransferred", Untransferred(data->second), false));
      COMOT_RETURN_IF_ERROR(add(PanelName(m), Transferred(data->second, **library), true));
    }
    return Status::Ok();
  }

  struct Judged {
    BehaviourRun run;
    std::vector<double> rows;  // the episode's raw feature rows
  };

  // Runs a configuration from preset `index`'s placement, judges its episode and measures coverage.
  Result<Judged> RunBehaviour(size_t index, const SwarmParams& params, const TransferLibrary* own, bool covered) {
    const int ticks = covered ? std::max(episode_ticks_, coverage_ticks_) : episode_ticks_;
    Result<Trajectory> ran = WithContext("running a behaviour on " + result_.description.name + ": ",
                                       FreshPlacements(platform_, StreamSeed(seed(), Stream::kEpisode, index))(params, ticks));
    if (!ran.ok()) return ran.status();
    const Trajectory& run = *ran;
    Judged j;
    j.rows = TrajectoryFeatures(FirstFrames(run, episode_ticks_), params);
    j.run.robot_params = params;
    j.run.own_reward = CumulativeReward(j.rows, robots_, in_.kb, own);
    j.run.judge_reward = CumulativeReward(j.rows, robots_, in_.kb, &judge_);
    j.run.polarisation = Polarisation(j.rows, robots_);
    const BehaviourVerdict verdict = truth_.JudgeBehaviour(FirstFrames(run, episode_ticks_));
    j.run.ground_truth_share = verdict.collective_share();
    j.run.collective = verdict.collective;
    if (covered) {
      j.run.has_coverage = true;
      j.run.coverage = MeasureCoverage(FirstFrames(run, coverage_ticks_), result_.description);
    }
    return j;
  }

  Result<PresetTuning> TunePreset(const Preset& preset, size_t index) {
    PresetTuning t;
    t.preset = preset.name;
    const Result<Judged> untuned = RunBehaviour(index, preset.params, nullptr, true);
    if (!untuned.ok()) return untuned.status();
    t.untuned = untuned->run;
    for (const Method& m : spec_.tuned) {
      Result<const TransferLibrary*> library = LibraryOf(m);
      if (!library.ok()) return library.status();
      const TransferLibrary* lib = *library;
      t.untuned_own_rewards.push_back(CumulativeReward(untuned->rows, robots_, in_.kb, lib));
      ComotTuner tuner(in_.policy);
      const RobotTuning tuning = TuneRobot(lib, result_.description, preset.params, tuner, in_.kb, BoidSpaceTuning{},
                                           StreamSeed(seed(), Stream::kTuning, index));
      result_.tune_seconds.push_back(tuning.seconds);
      const bool covered = std::find(spec_.covered.begin(), spec_.covered.end(), m) != spec_.covered.end();
      Result<Judged> judged = RunBehaviour(index, tuning.robot_chosen, lib, covered);
      if (!judged.ok()) return judged.status();
      BehaviourRun run = std::move(judged->run);
      run.steps = static_cast<int>(tuning.boid_trace.size());
      run.tune_seconds = tuning.seconds;
      t.tuned.push_back(std::move(run));
    }
    return t;
  }

  std::shared_ptr<SwarmPlatform> platform_;
  GroundTruth truth_;
  const PaperSpec& spec_;
  const PaperInputs& in_;
  const TransferLibrary& judge_;
  const StepDone& done_;
  SeedResult result_;
  int robots_ = 0, episode_ticks_ = 0, coverage_ticks_ = 0;
  std::vector<TransferLibrary> one_shot_, iterative_;  // aligned with spec_.variants
};

}  // namespace

std::string OptionsLabel(const LibraryOptions& o) {
  return std::string(ModeName(o.transfer.mode)) + " " + std::string(SelectionName(o.transfer.selection)) + " " +
         std::string(ViewName(o.view)) + " " + std::string(ConfigurationTransferName(o.configuration));
}

LibraryOptions PaperDefaultOptions() {
  LibraryOptions o;
  o.configuration = ConfigurationTransfer::kAlgorithm1;
  return o;
}

std::string Method::Label() const {
  return extraction == Extraction::kNone ? ExtractionName(extraction) : ExtractionName(extraction) + " " + OptionsLabel(options);
}

double PaperSpec::CoverageSeconds(const std::string& platform) const {
  return platform == "pioneer" ? pioneer_coverage_seconds : sphero_coverage_seconds;
}

int StepsPerSeed(const PaperSpec& spec, const PlatformDescription& platform, const std::vector<Preset>& presets) {
  // recording, one-shot builds, one growth per variant, recognition, one tuning per random preset
  return 3 + static_cast<int>(spec.variants.size() + PresetsOf(presets, platform.name, "random").size());
}

Result<TransferLibrary> BuildReferenceJudge(const std::string& platform, const PaperSpec& spec, const PaperInputs& in) {
  const std::shared_ptr<SwarmPlatform> p = in.make_platform(platform);
  Result<RobotDataset> data = Record(p, PresetsOf(in.presets, p->description().name),
                                     StreamSeed(spec.judge_seed, Stream::kJudge), spec.record_seconds);
  if (!data.ok()) return data.status();
  return WithContext("reference judge: ", BuildLibrary(in.source, *data, p->description(), PaperDefaultOptions()));
}

Result<SeedResult> RunPaperSeed(const std::string& platform, uint64_t seed, const PaperSpec& spec, const PaperInputs& in,
                                const TransferLibrary& judge, const StepDone& done) {
  std::shared_ptr<SwarmPlatform> simulation = in.make_platform(platform);
  Result<GroundTruth> truth = GroundTruth::For(simulation->description());
  if (!truth.ok()) return truth.status();
  return SeedRun(platform, std::move(simulation), std::move(*truth), seed, spec, in, judge, done).Run();
}

}  // namespace comot::experiments
