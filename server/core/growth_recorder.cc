#include "server/core/growth_recorder.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "engine/platform/platform_json.h"
#include "server/core/library_versions.h"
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

Status GrowthRecorder::Record(const GrowthIteration& it, std::int64_t tuned_behaviour_id, std::int64_t window_count) {
  const std::string& platform = context_.platform.name;
  const LibraryVersionRecord version = VersionRecordOf(
      it.library, "grow", context_.job_id, "growth iteration " + std::to_string(it.iteration), window_count);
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
    Result<int> added = t.AddLibraryVersionAndActivate(version);
    if (!added.ok()) return added.status();
    stored_version = *added;
    if (it.iteration > 0) {
      const std::string label = it.added_as_collective ? "collective" : "random";
      // The behaviour was stored unlabelled before its run (JobRunner); the verdict labels it with
      // the library built from it, so no version counts a behaviour the history does not judge.
      Result<BehaviourRecord> labelled = t.LabelBehaviour(tuned_behaviour_id, label);
      if (!labelled.ok()) return labelled.status();
      GrowthRecord step{0, platform, it.iteration, stored_version,
                        it.library.random_behaviours, it.library.collective_behaviours,
                        IterationMetrics(it, context_, tuned_behaviour_id).dump(), 0};
      step.label = label;
      step.ground_truth_share = it.ground_truth_share;
      step.library_structured_fraction = it.tuned_structured_fraction;
      step.explored = it.explored;
      Result<GrowthRecord> growth = t.AppendGrowth(std::move(step));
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
