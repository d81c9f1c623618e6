#include "server/core/growth_recorder.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "engine/platform/platform_json.h"
#include "server/core/library_versions.h"
#include "server/core/stored_frames.h"
#include "storage/store_transaction.h"

namespace comot {
namespace {

nlohmann::ordered_json IterationMetrics(const GrowthIteration& it, const GrowthJobContext& context,
                                        std::int64_t tuned_behaviour_id) {
  const auto from = context.behaviour_ids.find(it.tuned_from);
  return {{"job_id", context.job_id},
          {"tuned_from", it.tuned_from},
          {"tuned_from_behaviour_id", from != context.behaviour_ids.end() ? from->second : 0},
          {"tuned_behaviour_id", tuned_behaviour_id},
          {"tuned_params", SwarmParamsToJson(it.tuning.robot_chosen)},
          {"boid_params", SwarmParamsToJson(it.tuning.boid_chosen)},
          {"tuned_structured_fraction", it.tuned_structured_fraction},
          {"mean_config_kld", it.library.metrics.mean_config_kld},
          {"mean_feature_kld", it.library.metrics.mean_feature_kld}};
}

}  // namespace

std::string GrowthGatewayId(std::string_view job_id) { return "growth-" + std::string(job_id); }

Status GrowthRecorder::Record(const GrowthIteration& it, const RobotDataset& data, const Trajectory& tuned_run) {
  const std::string& platform = context_.platform.name;
  const LibraryVersionRecord version =
      VersionRecordOf(it.library, "grow", context_.job_id, "growth iteration " + std::to_string(it.iteration));
  const double progress = context_.planned_iterations > 0
                              ? std::min(1.0, static_cast<double>(it.iteration) / context_.planned_iterations)
                              : 0;
  const std::string progress_message = "iteration " + std::to_string(it.iteration) + " of " +
                                       std::to_string(context_.planned_iterations) + ": " +
                                       std::to_string(it.library.random_behaviours) + " random, " +
                                       std::to_string(it.library.collective_behaviours) + " collective";
  JobUpdate job_progress;
  job_progress.progress = progress;
  job_progress.message = progress_message;
  int stored_version = 0;
  Status status = store_.Transact([&](StoreTransaction& t) -> Status {
    std::int64_t tuned_behaviour_id = 0;
    if (it.iteration > 0) {
      Result<BehaviourRecord> tuned = t.AddBehaviour({0, platform, data.behaviours.back().name + "@" + context_.job_id,
                                                      "tuned", "collective", it.tuning.robot_chosen, 0});
      if (!tuned.ok()) return tuned.status();
      tuned_behaviour_id = tuned->id;
      Result<std::vector<std::uint8_t>> blob = EncodeTrajectoryFrames(tuned_run.frames);
      if (!blob.ok()) return blob.status();
      TelemetryWindow window;
      window.platform = platform;
      window.behaviour_id = tuned_behaviour_id;
      window.gateway_id = GrowthGatewayId(context_.job_id);
      window.sequence = it.iteration;
      window.robots = context_.platform.agent_count;
      window.frames = static_cast<int>(tuned_run.frames.size());
      window.tick_seconds = context_.platform.tick_seconds;
      window.label = "collective";
      window.frames_blob = std::move(*blob);
      if (Result<WindowAck> ack = t.InsertWindow(window); !ack.ok()) return ack.status();
    }
    Result<int> added = t.AddLibraryVersionAndActivate(version);
    if (!added.ok()) return added.status();
    stored_version = *added;
    if (it.iteration > 0) {
      Result<GrowthRecord> growth = t.AppendGrowth({0, platform, it.iteration, stored_version,
                                                    it.library.random_behaviours, it.library.collective_behaviours,
                                                    IterationMetrics(it, context_, tuned_behaviour_id).dump(), 0});
      if (!growth.ok()) return growth.status();
    }
    // Last, so a job finished meanwhile (cancelled, failed) refuses the whole iteration.
    return t.UpdateJob(context_.job_id, job_progress).status();
  });
  if (!status.ok()) return status;
  last_version_ = stored_version;
  iterations_ = it.iteration;
  observer_.OnActiveLibrary(platform, stored_version, it.library.random_behaviours, it.library.collective_behaviours);
  on_job_changed_();
  return Status::Ok();
}

}  // namespace comot
