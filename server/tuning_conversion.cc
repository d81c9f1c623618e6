#include "server/tuning_conversion.h"

#include "server/types_conversion.h"

namespace comot::server {

Result<TuneRequest> TuneRequestFromProto(const v1::TuneRequest& request) {
  TuneRequest tune;
  tune.platform = request.platform();
  Result<SwarmParams> params = ParamsFromProto(request.current_params(), "current_params");
  if (!params.ok()) return params.status();
  tune.current_params = *params;
  tune.recent_frames = FramesFromProto(request.recent_frames());
  Result<std::optional<int>> version =
      OptionalVersionFromProto(request.has_library_version(), request.library_version(), request.platform());
  if (!version.ok()) return version.status();
  tune.library_version = *version;
  // Absent fields keep the core request's defaults, which are the contract's; the core checks them.
  if (request.has_budget()) tune.budget = SaturatedInt(request.budget());
  if (request.has_seed()) tune.seed = request.seed();
  if (!request.tuner().empty()) tune.tuner = request.tuner();
  return tune;
}

void ToProto(const TuneOutcome& outcome, v1::TuneResponse* out) {
  out->set_tuner(outcome.tuner);
  ToProto(outcome.robot_params, out->mutable_robot_params());
  ToProto(outcome.boid_params, out->mutable_boid_params());
  ToProto(outcome.boid_start_params, out->mutable_boid_start_params());
  for (double reward : outcome.reward_trace) out->add_reward_trace(reward);
  out->set_steps(static_cast<std::uint32_t>(outcome.steps));
  out->set_library_version(outcome.library_version);
  out->set_seconds(outcome.seconds);
}

Result<LiveTuningStart> LiveStartFromProto(const v1::TuneLiveStart& start) {
  LiveTuningStart live;
  live.platform = start.platform();
  Result<SwarmParams> params = ParamsFromProto(start.current_params(), "current_params");
  if (!params.ok()) return params.status();
  live.current_params = *params;
  Result<std::optional<int>> version =
      OptionalVersionFromProto(start.has_library_version(), start.library_version(), start.platform());
  if (!version.ok()) return version.status();
  live.library_version = *version;
  if (start.has_max_steps()) live.max_steps = SaturatedInt(start.max_steps());
  if (start.has_target_reward()) live.target_reward = start.target_reward();
  return live;
}

void ToProto(const LiveProposal& proposal, v1::TuneLiveProposal* out) {
  out->set_step(static_cast<std::uint32_t>(proposal.step));
  ToProto(proposal.robot_params, out->mutable_robot_params());
  ToProto(proposal.boid_params, out->mutable_boid_params());
  out->set_run_seconds(proposal.run_seconds);
  if (proposal.last_reward) out->set_last_reward(*proposal.last_reward);
}

void ToProto(const LiveSession& session, v1::TuneLiveResult* out) {
  const LiveTuningResult& result = session.tuning;
  out->set_converged(result.converged);
  ToProto(result.robot_params, out->mutable_robot_params());
  ToProto(result.boid_params, out->mutable_boid_params());
  for (double reward : result.reward_trace) out->add_reward_trace(reward);
  out->set_steps(static_cast<std::uint32_t>(result.steps));
  out->set_library_version(session.library_version);
}

}  // namespace comot::server
