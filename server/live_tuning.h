// LiveTuning: CoMoT with the robots in the loop — the TuningService's TuneLive without gRPC: the
// engine's loop (engine/transfer/live_robot_tuning.h) through a stored library version, with the
// client's robots answering each proposal with the window they produced, checked by the telemetry
// rules.
//
// This sits beside server/core rather than in it because it is driven by a stream: the session owns
// the request thread for as long as the robots take.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "engine/common/status.h"
#include "engine/platform/swarm_platform.h"
#include "engine/transfer/live_robot_tuning.h"
#include "server/core/core_observer.h"
#include "server/core/service_core.h"

namespace comot::server {

inline constexpr int kMaxLiveSteps = 100;
inline constexpr int kDefaultLiveSteps = 10;
inline constexpr double kDefaultTargetReward = 4.0;  // f ≥ 0.9

struct LiveTuningStart {
  std::string platform;
  SwarmParams current_params;          // robot units, within the platform's bounds
  std::optional<int> library_version;  // the active version when absent
  int max_steps = kDefaultLiveSteps;   // 1 … kMaxLiveSteps
  double target_reward = kDefaultTargetReward;  // [−5, 5]
};

struct LiveSession {
  LiveTuningResult tuning;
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
Result<LiveSession> RunLiveTuning(ServiceCore& core, const LiveTuningStart& start, LiveTuningClient& client,
                                       CoreObserver& observer);

}  // namespace comot::server
