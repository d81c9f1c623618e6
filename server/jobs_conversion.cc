#include "server/jobs_conversion.h"

#include <array>
#include <utility>

#include <nlohmann/json.hpp>

#include "server/library_conversion.h"
#include "server/types_conversion.h"

namespace comot::server {
namespace {

constexpr std::array<std::pair<std::string_view, v1::Job::State>, 6> kStates = {{
    {"queued", v1::Job::QUEUED},
    {"running", v1::Job::RUNNING},
    {"succeeded", v1::Job::SUCCEEDED},
    {"failed", v1::Job::FAILED},
    {"cancelled", v1::Job::CANCELLED},
    {"interrupted", v1::Job::INTERRUPTED},
}};

}  // namespace

Status ToProto(const JobRecord& job, v1::Job* out) {
  out->set_id(job.id);
  out->set_kind(job.kind == "grow" ? v1::Job::GROW_LIBRARY
                : job.kind == "rebuild" ? v1::Job::REBUILD_LIBRARY
                                        : v1::Job::KIND_UNSPECIFIED);
  out->set_platform(job.platform);
  out->set_state(v1::Job::STATE_UNSPECIFIED);
  for (const auto& [name, state] : kStates) {
    if (job.state == name) out->set_state(state);
  }
  out->set_progress(job.progress);
  out->set_message(job.message);
  SetTimestamp(job.created_at_ms, out->mutable_created_at());
  SetTimestamp(job.updated_at_ms, out->mutable_updated_at());

  const nlohmann::json result = nlohmann::json::parse(job.result_json, nullptr, /*allow_exceptions=*/false);
  if (result.is_null()) return Status::Ok();  // "null" until the job reports a result
  if (!result.is_object()) return Status::Internal("job " + job.id + " has an unreadable result record");
  v1::JobResult* to = out->mutable_result();
  if (result.contains("library_version") && result["library_version"].is_number_integer()) {
    to->set_library_version(result["library_version"].get<std::int64_t>());
  }
  to->set_steps(result.value("steps", 0u));
  to->set_rejected(result.value("rejected", 0u));
  to->set_stop(result.value("stop", std::string()));
  if (result.contains("counts") && result["counts"].is_object()) {
    const nlohmann::json& counts = result["counts"];
    to->mutable_counts()->set_random(counts.value("random", std::uint64_t{0}));
    to->mutable_counts()->set_collective(counts.value("collective", std::uint64_t{0}));
    to->mutable_counts()->set_unlabelled(counts.value("unlabelled", std::uint64_t{0}));
  }
  return Status::Ok();
}

Result<std::string> JobStateFromProto(int state, std::string_view field) {
  for (const auto& [name, value] : kStates) {
    if (state == value) return std::string(name);
  }
  return Status::InvalidArgument(std::string(field) + ": " + std::to_string(state) +
                                 " is not one of QUEUED, RUNNING, SUCCEEDED, FAILED, CANCELLED, INTERRUPTED");
}

Result<GrowthRequest> GrowthRequestFromProto(const v1::GrowLibraryRequest& request) {
  Result<LibraryOptions> options =
      LibraryOptionsFromProto(request.mode(), request.view(), request.selection(), request.balance(),
                              request.configuration());
  if (!options.ok()) return options.status();
  // Fields left 0 keep the core's defaults, which are the contract's.
  GrowthRequest growth;
  growth.options = *options;
  growth.initial_random_behaviours = SaturatedInt(request.initial_random_behaviours());
  if (request.max_steps() != 0) growth.max_steps = SaturatedInt(request.max_steps());
  if (request.tune_budget() != 0) growth.tune_budget = SaturatedInt(request.tune_budget());
  if (request.run_seconds() != 0.0) growth.run_seconds = request.run_seconds();
  growth.seed = request.seed();
  if (!request.verification().empty()) {
    const std::optional<GrowthVerification> verification = GrowthVerificationFromName(request.verification());
    if (!verification) {
      return Status::InvalidArgument("verification: '" + request.verification() +
                                     "' is not one of ground_truth, none");
    }
    growth.verification = *verification;
  }
  return growth;
}

}  // namespace comot::server
