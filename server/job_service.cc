#include "server/job_service.h"

#include <chrono>

#include <google/protobuf/util/message_differencer.h>

#include "server/jobs_conversion.h"
#include "server/unary_call.h"

namespace comot::server {
namespace {

bool IsFinal(v1::Job::State state) {
  return state == v1::Job::SUCCEEDED || state == v1::Job::FAILED || state == v1::Job::CANCELLED ||
         state == v1::Job::INTERRUPTED;
}

class WatchReactor final : public StreamReactor<grpc::ServerWriteReactor<grpc::ByteBuffer>> {
 public:
  WatchReactor(StreamRuntime& streams, const Authenticator& auth, grpc::CallbackServerContext* context,
               JobRunner& jobs, const grpc::ByteBuffer& request)
      : StreamReactor(streams, auth, api::kWatchJob, context, /*time_limited=*/false), jobs_(jobs) {
    if (refused()) return;
    {
      std::lock_guard lock(mutex_);
      grpc::ByteBuffer bytes = request;
      if (!ParseRaw(bytes, &request_)) {
        EndLocked(NotAValidMessage(api::kWatchJob, 1, request_));
        return;
      }
      CheckLocked();
    }
    BeginTicking();
  }

 private:
  // A job changed (any job: the count is global), nothing is being read or waits to be sent.
  void TickLocked(std::chrono::steady_clock::time_point) override {
    if (!reading_ && unsent_locked() == 0 && jobs_.ChangeCount() != read_at_change_) CheckLocked();
  }

  void CheckLocked() {
    reading_ = true;
    read_at_change_ = jobs_.ChangeCount();
    PostWorkLocked([this] {
      Result<JobRecord> job = jobs_.WaitForJobChange(request_.job_id(), seen_, std::chrono::milliseconds(0));
      v1::Job update;
      grpc::Status status = job.ok() ? ToGrpcStatus(ToProto(*job, &update)) : ToGrpcStatus(job.status());
      std::lock_guard lock(mutex_);
      reading_ = false;
      if (!status.ok()) return EndLocked(std::move(status));
      seen_ = std::move(*job);
      if (sent_ && google::protobuf::util::MessageDifferencer::Equals(*sent_, update)) return;  // no news
      SendLocked(update);
      if (IsFinal(update.state())) EndLocked(grpc::Status::OK);
      sent_ = std::move(update);
    });
  }

  JobRunner& jobs_;
  v1::WatchJobRequest request_;
  bool reading_ = false;
  std::uint64_t read_at_change_ = 0;
  std::optional<JobRecord> seen_;
  std::optional<v1::Job> sent_;
};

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

grpc::ServerWriteReactor<grpc::ByteBuffer>* JobService::WatchJob(grpc::CallbackServerContext* context,
                                                                  const grpc::ByteBuffer* request) {
  return new WatchReactor(streams_, auth_, context, core_.jobs(), *request);
}

}  // namespace comot::server
