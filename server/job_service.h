// comot.v1.JobService over gRPC: GetJob, ListJobs and CancelJob through the JobApi handlers their
// HTTP twins call too, and WatchJob, which streams a job's every change until it ends: a callback
// reactor (stream_reactor.h) that reads the job again, on the work pool, whenever a job has changed.
#pragma once

#include "comot/v1/jobs.grpc.pb.h"
#include "server/auth.h"
#include "server/stream_reactor.h"
#include "server/core/service_core.h"
#include "server/job_api.h"

namespace comot::server {

class JobService final : public v1::JobService::WithRawCallbackMethod_WatchJob<v1::JobService::Service> {
 public:
  JobService(JobApi& api, ServiceCore& core, const Authenticator& auth, StreamRuntime& streams)
      : api_(api), core_(core), auth_(auth), streams_(streams) {}

  grpc::Status GetJob(grpc::ServerContext* context, const v1::GetJobRequest* request, v1::Job* response) override;
  grpc::Status ListJobs(grpc::ServerContext* context, const v1::ListJobsRequest* request,
                        v1::ListJobsResponse* response) override;
  grpc::Status CancelJob(grpc::ServerContext* context, const v1::CancelJobRequest* request,
                         v1::Job* response) override;
  grpc::ServerWriteReactor<grpc::ByteBuffer>* WatchJob(grpc::CallbackServerContext* context,
                                                      const grpc::ByteBuffer* request) override;

 private:
  JobApi& api_;
  ServiceCore& core_;
  const Authenticator& auth_;
  StreamRuntime& streams_;
};

}  // namespace comot::server
