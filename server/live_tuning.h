// LiveTuning: CoMoT with the robots in the loop — the TuningService's TuneLive without gRPC.
//
// The tuner runs in boid space exactly as in offline tuning (LibraryTuner), but its evaluator is the
// client's robots: each configuration it tries is mapped to the robot (B2R) and proposed, the client
// runs it and answers with the window its robots produced, and that window is judged as the server
// judges every robot window — its temporal features mapped into boid space by the library (R2B) and
// classified by the knowledge base, f → reward 5(2f − 1). The session ends when an observed reward
// reaches the target (converged) or after max_steps proposals; the answer is the best-rewarded
// configuration observed.
//
// This sits beside server/core rather than in it because it is driven by a stream: the session owns
// the request thread for as long as the robots take.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/common/status.h"
#include "engine/platform/swarm_platform.h"
#include "server/core/core_observer.h"
#include "server/core/service_core.h"

namespace comot::server {

inline constexpr int kMaxLiveSteps = 100;
inline constexpr int kDefaultLiveSteps = 10;
inline constexpr double kDefaultTargetReward = 4.0;  // f ≥ 0.9
inline constexpr int kTicksPerLiveWindow = 10;

struct LiveTuningStart {
  std::string platform;
  SwarmParams current_params;          // robot units, within the platform's bounds
  std::optional<int> library_version;  // the active version when absent
  int max_steps = kDefaultLiveSteps;   // 1 … kMaxLiveSteps
  double target_reward = kDefaultTargetReward;  // [−5, 5]
};

struct LiveProposal {
  int step = 0;  // 1, 2, …
  SwarmParams robot_params;
  SwarmParams boid_params;
  double run_seconds = 0.0;  // ten control ticks of the platform
  std::optional<double> last_reward;
};

struct LiveTuningResult {
  bool converged = false;
  SwarmParams robot_params;  // the best-rewarded configuration observed
  SwarmParams boid_params;
  std::vector<double> reward_trace;
  int steps = 0;
  int library_version = 0;
};

// The session's side of the conversation, implemented by the transport.
class LiveTuningClient {
 public:
  virtual ~LiveTuningClient() = default;
  // Sends a proposal; false when the client can no longer be reached.
  virtual bool Propose(const LiveProposal& proposal) = 0;
  // Waits for the frames answering proposal `step`: CANCELLED when the client ended the session,
  // INVALID_ARGUMENT for a message that is not that answer.
  virtual Result<std::vector<TrajectoryFrame>> Observe(int step) = 0;
};

// Runs one session. Before the first proposal: NOT_FOUND for an unknown platform or version,
// INVALID_ARGUMENT for a start out of range, FAILED_PRECONDITION when the platform has no library.
// Afterwards the client's errors end it, and so do frames that break the telemetry rules
// (INVALID_ARGUMENT naming "observation.frames[…]"). A finished session is reported to `observer`.
Result<LiveTuningResult> RunLiveTuning(ServiceCore& core, const LiveTuningStart& start, LiveTuningClient& client,
                                       CoreObserver& observer);

}  // namespace comot::server
