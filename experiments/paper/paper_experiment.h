// The paper's experiments (§4) on one platform simulation and one seed: record the presets, build the
// one-shot libraries and grow the iterative ones, recognise fresh recordings (Table 3), tune the random
// presets through every method and run what comes out (Fig. 8–9) with its coverage (Table 4, Fig. 12),
// and summarise the feature distributions before and after transfer (Fig. 6–7). paper_report.h turns
// the results of all seeds into docs/results.md.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/coverage/coverage.h"
#include "engine/platform/presets.h"
#include "engine/platform/swarm_platform.h"
#include "engine/recognition/knowledge_base.h"
#include "engine/transfer/robot_recognition.h"
#include "engine/transfer/source_statistics.h"
#include "engine/transfer/transfer_library.h"
#include "engine/tuning/comot_policy.h"
#include "experiments/extraction.h"

namespace comot::experiments {


// How robot data reaches the knowledge base and CoMoT: no library, or a library extracted one way
// with some options.
struct Method {
  Extraction extraction = Extraction::kNone;
  LibraryOptions options;

  // "one-shot robust same_name recognition algorithm1"; "no transfer" without a library.
  std::string Label() const;
  bool operator==(const Method& other) const { return Label() == other.Label(); }
};
std::string OptionsLabel(const LibraryOptions& options);
// The paper's path with this project's robust mode: robust, same_name, recognition view, Algorithm 1
// for the configurations. The experiments' "default method", the reference judge's options and the
// iterative loop's (the paper's, unverified) stay the paper's although the server's defaults moved
// to grounded transfer and verified growth; docs/outcomes.md measures those.
LibraryOptions PaperDefaultOptions();

struct PaperSpec {
  std::vector<uint64_t> seeds;
  double record_seconds = 30.0;  // platform time per recorded behaviour, as in the paper
  int windows = 100;             // ten-tick windows of the episode that judges a behaviour
  double pioneer_coverage_seconds = 300.0;  // the paper's Pioneer coverage times reach 4.5 min
  double sphero_coverage_seconds = 120.0;   // the paper runs the BOLTs for 2 min
  uint64_t judge_seed = 1000;    // the reference judge's recordings; disjoint from the experiment seeds
  // Library options built one-shot and grown iteratively on every seed.
  std::vector<LibraryOptions> variants;
  // Methods every random preset is tuned with (their libraries among `variants`).
  std::vector<Method> tuned;
  // Methods whose tuned behaviours also run for the coverage time (the untuned presets always do).
  std::vector<Method> covered;

  double CoverageSeconds(const std::string& platform) const;
};

// What one tuned (or untuned) behaviour did on the platform.
struct BehaviourRun {
  SwarmParams robot_params;
  double own_reward = 0.0;    // judged through the library it was tuned with (or without one)
  double judge_reward = 0.0;  // judged through the common reference library
  double polarisation = 0.0;  // |mean heading vector| over the episode; needs no library
  // The ground truth's verdict on the episode (engine/recognition/ground_truth.h): its share of
  // collective windows after the transient, and whether that makes the behaviour collective.
  double ground_truth_share = 0.0;
  bool collective = false;
  int steps = 0;              // CoMoT steps of the tuning
  double tune_seconds = 0.0;
  bool has_coverage = false;
  CoverageCurve coverage;
};

struct PresetTuning {
  std::string preset;
  BehaviourRun untuned;
  std::vector<double> untuned_own_rewards;  // the untuned run judged by each tuned method's judge
  std::vector<BehaviourRun> tuned;          // one per PaperSpec::tuned
};

struct RecognitionResult {
  Method method;
  RecognitionScores scores;
};

// One iteration of Fig. 4 (iteration ≥ 1): the behaviour tuned and added to the library.
struct GrowthStep {
  std::string tuned_from;
  double boid_wa = 0.0, robot_wa = 0.0;  // the tuned alignment weight before and after B2R
  double own_fraction = 0.0;    // structured share of its run through the library it was tuned with
  double judge_fraction = 0.0;  // the same through the reference judge
  double polarisation = 0.0;
  double ground_truth_share = 0.0;  // of the run's windows after the transient
};

struct GrowthRecord {
  LibraryOptions options;
  std::vector<GrowthStep> steps;
  bool balanced = false;
};

// One feature-distribution summary of Fig. 6–7 on the recognition view.
struct DistributionPanel {
  std::string name;
  DistributionSet set;
  bool drawn = false;  // part of the histogram picture (the rest only of the tables)
};

struct SeedResult {
  std::string platform;  // short name: pioneer / sphero
  PlatformDescription description;
  std::vector<Preset> presets;  // the platform's
  uint64_t seed = 0;
  std::vector<RecognitionResult> recognition;
  std::vector<double> fresh_polarisation;  // per preset of the recognition recordings; needs no library
  std::vector<double> fresh_ground_truth;  // the same recordings' share of collective windows
  std::vector<PresetTuning> tuning;
  std::vector<GrowthRecord> growth;  // one per PaperSpec::variants
  std::vector<DistributionPanel> distributions;  // [0] is the boid source
  std::vector<double> build_seconds;  // every BuildLibrary on this seed's robot rows
  std::vector<double> tune_seconds;   // every TuneRobot
  int64_t one_shot_robot_rows = 0;
};

struct PaperInputs {
  const KnowledgeBase& kb;
  const ComotPolicy& policy;
  const SourceStatistics& source;
  const std::vector<Preset>& presets;  // every platform's (Tables 1–2)
  // A fresh simulation by the name the results carry ("pioneer", "sphero"); each seed builds its
  // own, so seeds may run in parallel.
  std::function<std::unique_ptr<SwarmPlatform>(const std::string& name)> make_platform;
};

// Called after each step of a seed's work with what was done (for progress on stderr).
using StepDone = std::function<void(const std::string& what)>;
// Steps RunPaperSeed reports on `platform`, for a progress total.
int StepsPerSeed(const PaperSpec& spec, const PlatformDescription& platform, const std::vector<Preset>& presets);

// The reference judge of a platform: the one-shot library with default options (robust, same_name,
// recognition view) from recordings of seed `spec.judge_seed`.
Result<TransferLibrary> BuildReferenceJudge(const std::string& platform, const PaperSpec& spec, const PaperInputs& in);

// Everything above for one platform and seed. Builds its own platform instances, so seeds may run in
// parallel threads.
Result<SeedResult> RunPaperSeed(const std::string& platform, uint64_t seed, const PaperSpec& spec, const PaperInputs& in,
                                const TransferLibrary& judge, const StepDone& done);

}  // namespace comot::experiments
