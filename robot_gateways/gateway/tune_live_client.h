// The robots' side of TuningService.TuneLive (proto/comot/v1/tuning.proto; comot-gateway tune-live):
// the server proposes a configuration, the robots run it for the proposal's run_seconds from where
// they are — real robots cannot be put back, so the swarm is placed once, at the start — and the
// frames go back as the observation, until the server's stop rule (target reward reached) or its
// step budget ends the session with the best configuration observed.
//
// The server's reward is the library judging its own proposal; whether the tuned configuration
// really swarms is then measured on the robots by the library-free ground truth
// (engine/recognition/ground_truth.h, VerifyOnRobots).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>

#include "comot/v1/tuning.pb.h"
#include "contract/client_channel.h"
#include "engine/platform/swarm_platform.h"
#include "engine/recognition/ground_truth.h"
#include "robot_gateways/gateway/run_executor.h"

namespace comot::gateway {

struct TuneLiveOptions {
  SwarmParams start;  // the robots' current configuration, robot units
  std::optional<std::int64_t> library_version;  // the active one when absent
  std::optional<std::uint32_t> max_steps;       // the server's default (10) when absent
  std::optional<double> target_reward;          // the server's default (4.0) when absent
  std::uint64_t seed = 1;                       // placement of simulated robots
  RunPacing pacing;
};

// Runs one session. The server's refusal (unknown platform or version, no library, a start out of
// bounds) is the status; so is a proposal the robots cannot run (INVALID_ARGUMENT naming the
// parameter; the session is cancelled) or `stop()` turning true (CANCELLED). `on_proposal` sees
// each proposal before the robots run it, for the log.
grpc::Status TuneLiveOnRobots(const contract::ClientChannel& channel, SwarmPlatform& swarm,
                              const TuneLiveOptions& options,
                              const std::function<void(const v1::TuneLiveProposal&)>& on_proposal,
                              const std::function<bool()>& stop, v1::TuneLiveResult* result);

// Runs `params` on the robots for `seconds` from where they are and judges the run with the platform's
// ground truth. INVALID_ARGUMENT for parameters the robots cannot run, FAILED_PRECONDITION for a
// platform without collective criteria or a run too short for one judged window, CANCELLED on stop().
Result<BehaviourVerdict> VerifyOnRobots(SwarmPlatform& swarm, const SwarmParams& params, double seconds,
                                        const RunPacing& pacing, const std::function<bool()>& stop);

}  // namespace comot::gateway
