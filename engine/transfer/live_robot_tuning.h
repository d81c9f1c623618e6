// Tuning with the robots in the loop (the TuningService's TuneLive; issue 12): the tuner runs in boid
// space exactly as offline (robot_tuning.h), but each configuration it tries is mapped to the robot
// (B2R), run there for one window, and that window is judged as every robot window is — its
// temporal features mapped into boid space by the library (R2B) and classified by the knowledge
// base, f → reward 5(2f − 1). The session ends when an observed reward reaches the target
// (converged) or after `max_steps` windows; the answer is the best-rewarded configuration observed.
// Without a library robot values are read as boid values (the paper's "no transfer").
//
// One loop serves the server (the robots are a gateway or a TuneLive client) and the experiments
// (the robots are a simulation): the caller says how a window is observed.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "engine/common/status.h"
#include "engine/platform/swarm_platform.h"
#include "engine/recognition/knowledge_base.h"
#include "engine/transfer/transfer_library.h"
#include "engine/tuning/tuner.h"

namespace comot {

inline constexpr int kTicksPerLiveWindow = 10;

// One window the robots are asked to run: the configuration in robot units (and where it came from
// in boid space), the reward of the previous window if any.
struct LiveProposal {
  int step = 0;  // 1, 2, …
  SwarmParams robot_params;
  SwarmParams boid_params;
  double run_seconds = 0.0;  // kTicksPerLiveWindow control ticks of the robot
  std::optional<double> last_reward;
};

// Runs a proposal on the robots and returns the window they produced; an error ends the session and
// is returned by TuneWithRobots.
using ObserveRobots = std::function<Result<Trajectory>(const LiveProposal& proposal)>;

struct LiveTuningResult {
  bool converged = false;
  SwarmParams robot_params;  // the best-rewarded configuration observed
  SwarmParams boid_params;
  std::vector<double> reward_trace;  // one per observed window
  int steps = 0;
};

Result<LiveTuningResult> TuneWithRobots(const TransferLibrary* library, const PlatformDescription& robot,
                                        const SwarmParams& robot_start, Tuner& tuner, const KnowledgeBase& kb,
                                        int max_steps, double target_reward, const ObserveRobots& observe);

}  // namespace comot
