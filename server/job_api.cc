#include "server/job_api.h"

#include <algorithm>

#include "server/jobs_conversion.h"
#include "server/pagination.h"
#include "server/unary_call.h"

namespace comot::server {
namespace {

Status JobToProto(const JobRecord& job, v1::Job* out) { return ToProto(job, out); }

}  // namespace

grpc::Status JobApi::GetJob(const v1::GetJobRequest& request, v1::Job* response) {
  return Answer(core_.jobs().GetJob(request.job_id()), response, JobToProto);
}

grpc::Status JobApi::ListJobs(const v1::ListJobsRequest& request, v1::ListJobsResponse* response) {
  std::optional<std::string> state;
  if (request.has_state()) {
    Result<std::string> name = JobStateFromProto(request.state(), "state");
    if (!name.ok()) return ToGrpcStatus(name.status());
    state = *name;
  }
  Result<std::vector<JobRecord>> jobs = core_.jobs().ListJobs(state);
  if (jobs.ok()) {
    if (!request.platform().empty()) {
      std::erase_if(*jobs, [&](const JobRecord& job) { return job.platform != request.platform(); });
    }
    std::reverse(jobs->begin(), jobs->end());  // newest first
  }
  return Answer(jobs, response, [&](const std::vector<JobRecord>& all, v1::ListJobsResponse* out) {
    Result<std::span<const JobRecord>> page = Page(
        all, request.page_size(), request.page_token(), [](const JobRecord& job) { return job.id; },
        out->mutable_next_page_token());
    if (!page.ok()) return page.status();
    for (const JobRecord& job : *page) COMOT_RETURN_IF_ERROR(ToProto(job, out->add_jobs()));
    return Status::Ok();
  });
}

grpc::Status JobApi::CancelJob(const v1::CancelJobRequest& request, v1::Job* response) {
  return Answer(core_.jobs().CancelJob(request.job_id()), response, JobToProto);
}

}  // namespace comot::server
