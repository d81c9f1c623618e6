// Extraction of a platform's transfer library (Fig. 3–4), as one engine function over callbacks so
// the offline experiments and the server's growth job run the same loop: the caller says how a
// configuration is run on the platform (a simulation here, a gateway in the server) and where each
// library version goes (a list here, the SQLite store there).
//
// One-shot (Fig. 3): record the random presets (Table 1) and the hand-crafted collective ones
// (Table 2), build the library once.
// Iterative (Fig. 4): start from random behaviours only. While collective and random behaviours do
// not balance, take the next random behaviour, R2B its configuration, tune it with CoMoT in boid
// space, B2R the result, run it on the platform, add its telemetry as a collective behaviour and
// rebuild — one behaviour per iteration, as the paper adds "the automatically tuned behavior".
#pragma once

#include <functional>
#include <string>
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

struct GrowthSpec {
  LibraryOptions library;
  BoidSpaceTuning tuning;
  int ticks_per_behaviour = 120;
  int max_iterations = 24;  // stops the loop even if the counts never balance
  uint64_t seed = 1;        // tuner and boid-swarm seeds derive from it per iteration
};

struct GrowthIteration {
  int iteration = 0;      // 0 is the library of the initial data
  std::string tuned_from;  // the random behaviour tuned in this iteration ("" for iteration 0)
  RobotTuning tuning;     // how it was tuned (empty for iteration 0)
  // The knowledge base's share of structured rows of the tuned behaviour's run, through the library
  // it was tuned with: did the tuned behaviour look collective before it was added?
  double tuned_structured_fraction = 0.0;
  TransferLibrary library;  // built after this iteration's behaviour was added
};

// Receives every library version as it is built, with the data it was built from. A non-OK status
// (a store failure, a cancelled job) stops the loop and is returned.
using StoreIteration = std::function<Status(const GrowthIteration& iteration, const RobotDataset& data)>;

struct GrowthResult {
  RobotDataset data;
  TransferLibrary library;  // the last version
  int iterations = 0;       // behaviours added
  bool balanced = false;
};

// Runs a configuration on the platform as the behaviour `name` (the growth loop names each tuned
// behaviour); the server stores the behaviour first so the run's telemetry is filed under it.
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
