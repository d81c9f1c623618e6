#include "server/job_service.h"

#include <chrono>

#include <google/protobuf/util/message_differencer.h>

#include "server/jobs_conversion.h"
#include "server/unary_call.h"

namespace comot::server {
namespace {

// How often a watch without news looks whether its client has gone or the server is stopping.
constexpr std::chrono::milliseconds kWatchPoll(250);

bool IsFinal(v1::Job::State state) {
  return state == v1::Job::SUCCEEDED || state == v1::Job::FAILED || state == v1::Job::CANCELLED;
}

}  // namespace

grpc::Status JobService::GetJob(grpc::ServerContext* context, const v1::GetJobRequest* request, v1::Job* response) {
  return ServeUnary(auth_, api::kGetJob, *context, api_, &JobApi::GetJob, *request, response);
}

grpc::Status JobService::ListJobs(grpc::ServerContext* context, const v1::ListJobsRequest* request,
                                  v1::ListJobsResponse* response) {
  return ServeUnary(auth_, api::kListJobs, *context, api_, &JobApi::ListJobs, *request, response);
}

grpc::Status JobService::CancelJob(grpc::ServerContext* context, const v1::CancelJobRequest* request,
                                   v1::Job* response) {
  return ServeUnary(auth_, api::kCancelJob, *context, api_, &JobApi::CancelJob, *request, response);
}

grpc::Status JobService::WatchJob(grpc::ServerContext* context, const v1::WatchJobRequest* request,
                                  grpc::ServerWriter<v1::Job>* writer) {
  if (grpc::Status allowed = auth_.Check(api::kWatchJob.access, *context); !allowed.ok()) return allowed;
  std::optional<JobRecord> seen;
  std::optional<v1::Job> sent;
  while (!context->IsCancelled()) {
    Result<JobRecord> job = core_.jobs().WaitForJobChange(request->job_id(), seen, kWatchPoll);
    if (!job.ok()) return ToGrpcStatus(job.status());
    v1::Job update;
    if (grpc::Status converted = ToGrpcStatus(ToProto(*job, &update)); !converted.ok()) return converted;
    seen = std::move(*job);
    if (sent && google::protobuf::util::MessageDifferencer::Equals(*sent, update)) continue;  // a poll, no news
    if (!writer->Write(update)) break;
    if (IsFinal(update.state())) return grpc::Status::OK;
    sent = std::move(update);
  }
  return grpc::Status(grpc::StatusCode::CANCELLED, "the watch ended before the job did");
}

}  // namespace comot::server
