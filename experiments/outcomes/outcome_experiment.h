// The outcome experiment of issue 12: does tuning through a transfer library make the robots swarm,
// judged by the library-free ground truth (engine/recognition/ground_truth.h) rather than by any
// library? On one platform simulation and one seed it
//  - builds each method's library: none, one-shot (Table 1–2 presets recorded, Fig. 3) or
//    iterative (random presets only, grown by the engine's GrowLibrary, Fig. 4, verified or the
//    paper's unverified loop), with the method's configuration transfer;
//  - tunes every start — the random presets (Table 1) and configurations drawn uniformly within the
//    platform's bounds — with CoMoT through that library and runs the result for an episode, paired
//    (every method's run of a start has the same placement);
//  - judges each run by the ground truth (share of collective windows after the transient, the
//    verdict, the contact share of the pile-up guard) and by the method's own library (cumulative
//    reward Σ 5(2f − 1)), side by side;
//  - tunes every start again with the robots in the loop (engine/transfer/live_robot_tuning.h, the
//    server's TuneLive): the swarm keeps running while CoMoT proposes one window at a time, judged
//    by the library; the ground truth watches each window (windows to the first collective one) and
//    judges the session's answer in an episode of its own;
//  - scores each library as a judge: window balanced accuracy against the ground truth over the
//    seed's shared fresh runs (untuned starts and every method's tuned runs), and recognition per
//    behaviour of fresh preset recordings against the paper's labels and against measured ones.
// outcome_report.h turns the seeds' results into docs/outcomes.md.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/platform/presets.h"
#include "engine/platform/swarm_platform.h"
#include "engine/recognition/knowledge_base.h"
#include "engine/transfer/library_growth.h"
#include "engine/transfer/robot_recognition.h"
#include "engine/transfer/source_statistics.h"
#include "engine/tuning/comot_policy.h"
#include "experiments/extraction.h"

namespace comot::experiments {

struct OutcomeMethod {
  std::string name;  // the row's label in the report
  Extraction extraction = Extraction::kNone;
  ConfigurationTransfer configuration = ConfigurationTransfer::kGrounded;
  GrowthVerification verification = GrowthVerification::kGroundTruth;  // iterative only
};

// no library; one-shot and the paper's unverified iterative loop with algorithm1 (the paper's
// path); one-shot, unverified iterative and verified iterative with grounded transfer (the design).
std::vector<OutcomeMethod> DefaultOutcomeMethods();

struct OutcomeSpec {
  int uniform_starts = 10;        // per seed, besides the random presets
  double record_seconds = 30.0;   // per recorded preset, as in the paper
  double growth_run_seconds = 40.0;  // per behaviour the growth loop runs (30 s judged after the transient)
  int max_growth_iterations = 24;
  int episode_windows = 100;      // ten-tick windows of the run that judges a tuned start
  int tune_budget = 10;           // CoMoT steps in boid space, as the paper
  int live_steps = 10;            // windows a live session may propose (TuneLive's default)
  double live_target_reward = 4.0;  // a live session ends when the library rewards a window this much
  std::vector<OutcomeMethod> methods = DefaultOutcomeMethods();
};

struct OutcomeInputs {
  const KnowledgeBase& kb;
  const ComotPolicy& policy;
  const SourceStatistics& source;
  const std::vector<Preset>& presets;  // the platform's (Tables 1–2)
  // A fresh simulation of the platform (each seed builds its own, so seeds may run in parallel).
  std::function<std::unique_ptr<SwarmPlatform>()> make_platform;
};

// One configuration run for an episode, judged both ways.
struct JudgedRun {
  std::string start;        // "PR3" or "uniform 4"
  SwarmParams params;       // what ran, robot units
  double ground_truth_share = 0.0;  // of windows after the transient
  bool collective = false;          // the ground truth's verdict
  double contact_share = 0.0;       // robots nearer than contact_distance to another, mean
  double polarisation = 0.0;
  double library_reward = 0.0;      // Σ 5(2f − 1) over the episode through the run's library
};

// One start tuned with the robots in the loop.
struct LiveRun {
  int steps = 0;            // windows proposed
  bool converged = false;   // the library rewarded a window with the target
  std::optional<int> windows_to_collective;  // the first proposed window the ground truth calls collective
  JudgedRun result;         // the session's answer, run for an episode
};

struct GrowthSummary {
  int iterations = 0, rejected = 0;
  bool balanced = false;
  GrowthStop stop = GrowthStop::kIterationCap;
};

struct MethodOutcome {
  OutcomeMethod method;
  std::vector<JudgedRun> tuned;  // one per start, in the seed's start order
  std::vector<LiveRun> live;     // the same starts tuned live
  double judge_balanced_accuracy = 0.0;  // windows of the seed's fresh runs vs the ground truth
  int judge_windows = 0;                 // how many windows that was
  // Fresh recordings of the presets, per behaviour: against the paper's labels (Tables 1–2) and
  // against the ground truth's verdict on each recording.
  double recognition_vs_paper = 0.0;
  double recognition_vs_measured = 0.0;
  std::optional<GrowthSummary> growth;  // iterative methods
};

struct SeedOutcome {
  std::string platform;
  uint64_t seed = 0;
  std::vector<JudgedRun> untuned;  // each start as it is
  std::vector<MethodOutcome> methods;
  // The fresh preset recordings: name, the paper's label, the ground truth's.
  struct PresetVerdict {
    std::string name;
    bool paper_collective = false;
    bool measured_collective = false;
    double ground_truth_share = 0.0;
  };
  std::vector<PresetVerdict> presets;
};

// Everything above for one seed; INVALID_ARGUMENT for a spec that cannot run (no methods, an
// episode or growth run too short to judge), FAILED_PRECONDITION for a platform without physics
// or collective criteria.
Result<SeedOutcome> RunOutcomeSeed(uint64_t seed, const OutcomeSpec& spec, const OutcomeInputs& in);

}  // namespace comot::experiments
