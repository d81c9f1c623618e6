// Extraction of a platform's transfer library (Fig. 3–4), as one engine function over callbacks so
// the offline experiments and the server's growth job run the same loop: the caller says how a
// configuration is run on the platform (a simulation here, a gateway in the server) and where each
// library version goes (a list here, the SQLite store there).
//
// One-shot (Fig. 3): record the random presets (Table 1) and the hand-crafted collective ones
// (Table 2), build the library once.
// Iterative (Fig. 4): start from random behaviours only. While collective and random behaviours do
// not balance, take the next random behaviour, R2B its configuration, tune it with CoMoT in boid
// space, B2R the result, run it on the platform, add its telemetry and rebuild — one behaviour per
// iteration, as the paper adds "the automatically tuned behavior".
//
// Verified growth (issue 12, the default): the paper adds every tuned behaviour as collective, but a
// library cannot verify itself (its own f for tuned behaviours was 0.02–0.08 while they were added as
// collective; a random-only Pioneer library gave f = 0.69–0.92 to behaviours that do not swarm). So
// each tuned behaviour is judged on the robots by the library-free ground truth
// (engine/recognition/ground_truth.h) and added as collective only when it passes, as random when it
// does not; every third iteration tunes a configuration drawn uniformly within the robot's bounds
// instead of the next random behaviour, so the loop explores beyond what the random behaviours span;
// and the loop stops on balance, after `max_rejections_in_a_row` rejections in a row, or at the cap.
// GrowthVerification::kNone is the paper's literal loop, kept for comparison.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/platform/presets.h"
#include "engine/platform/swarm_platform.h"
#include "engine/transfer/robot_tuning.h"
#include "engine/tuning/tuner_evaluation.h"

namespace comot {

// Runs one configuration and keeps its telemetry as a behaviour.
Result<RobotBehaviour> RecordBehaviour(const RunOnPlatform& run, std::string name, const SwarmParams& params,
                                       bool collective, int ticks);

// Records presets: intent "collective" → collective, anything else → random.
Result<RobotDataset> RecordPresets(const std::vector<Preset>& presets, const RunOnPlatform& run, int ticks);

enum class GrowthVerification { kGroundTruth, kNone };
std::string_view GrowthVerificationName(GrowthVerification verification);  // "ground_truth" / "none"
std::optional<GrowthVerification> GrowthVerificationFromName(std::string_view name);

struct GrowthSpec {
  LibraryOptions library;
  BoidSpaceTuning tuning;
  int ticks_per_behaviour = 120;
  int max_iterations = 24;  // stops the loop even if the counts never balance
  uint64_t seed = 1;        // tuner, boid-swarm and exploration seeds derive from it per iteration
  GrowthVerification verification = GrowthVerification::kGroundTruth;
  int explore_every = 3;             // every n-th iteration tunes a uniform draw (0: never)
  int max_rejections_in_a_row = 6;   // with verification: stop when this many fail in a row (0: never)
};

enum class GrowthStop { kBalanced, kRejections, kIterationCap };
std::string_view GrowthStopName(GrowthStop stop);  // "balanced" / "rejections" / "iteration cap"

struct GrowthIteration {
  int iteration = 0;      // 0 is the library of the initial data
  // The random behaviour tuned in this iteration, or "uniform draw" when it explored ("" for
  // iteration 0).
  std::string tuned_from;
  bool explored = false;
  RobotTuning tuning;     // how it was tuned (empty for iteration 0)
  // The knowledge base's share of structured rows of the tuned behaviour's run, through the library
  // it was tuned with: the library's own verdict, which the loop does not trust.
  double tuned_structured_fraction = 0.0;
  // The ground truth's verdict on the run: its share of collective windows (none with kNone), and
  // whether the behaviour was added as collective (with kNone, always, as the paper does).
  std::optional<double> ground_truth_share;
  bool added_as_collective = false;
  TransferLibrary library;  // built after this iteration's behaviour was added
};

// Receives every library version as it is built, with the data it was built from. A non-OK status
// (a store failure, a cancelled job) stops the loop and is returned.
using StoreIteration = std::function<Status(const GrowthIteration& iteration, const RobotDataset& data)>;

struct GrowthResult {
  RobotDataset data;
  TransferLibrary library;  // the last version
  int iterations = 0;       // behaviours added
  int rejected = 0;         // of them, added as random because the ground truth rejected them
  bool balanced = false;
  GrowthStop stop = GrowthStop::kIterationCap;
};

// Runs a configuration on the platform as the behaviour `name` (the growth loop names each tuned
// behaviour); the server stores the behaviour first so the run's telemetry is filed under it.
// FAILED_PRECONDITION from GrowLibrary when verification is asked for on a platform without
// collective criteria.
using RunNamedBehaviour =
    std::function<Result<Trajectory>(const std::string& name, const SwarmParams& params, int ticks)>;

Result<GrowthResult> GrowLibrary(const SourceStatistics& source, RobotDataset initial, const PlatformDescription& robot,
                                 const RunNamedBehaviour& run, const TunerFactory& make_tuner, const KnowledgeBase& kb,
                                 const GrowthSpec& spec, const StoreIteration& store);
// The same for callers that need no names (simulations).
Result<GrowthResult> GrowLibrary(const SourceStatistics& source, RobotDataset initial, const PlatformDescription& robot,
                                 const RunOnPlatform& run, const TunerFactory& make_tuner, const KnowledgeBase& kb,
                                 const GrowthSpec& spec, const StoreIteration& store);

}  // namespace comot
