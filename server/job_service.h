// comot.v1.JobService over gRPC: GetJob, ListJobs and CancelJob through the JobApi handlers their
// HTTP twins call too, and WatchJob, which streams a job's every change until it ends.
#pragma once

#include "comot/v1/jobs.grpc.pb.h"
#include "server/auth.h"
#include "server/core/service_core.h"
#include "server/job_api.h"

namespace comot::server {

class JobService final : public v1::JobService::Service {
 public:
  JobService(JobApi& api, ServiceCore& core, const Authenticator& auth) : api_(api), core_(core), auth_(auth) {}

  grpc::Status GetJob(grpc::ServerContext* context, const v1::GetJobRequest* request, v1::Job* response) override;
  grpc::Status ListJobs(grpc::ServerContext* context, const v1::ListJobsRequest* request,
                        v1::ListJobsResponse* response) override;
  grpc::Status CancelJob(grpc::ServerContext* context, const v1::CancelJobRequest* request,
                         v1::Job* response) override;
  grpc::Status WatchJob(grpc::ServerContext* context, const v1::WatchJobRequest* request,
                        grpc::ServerWriter<v1::Job>* writer) override;

 private:
  JobApi& api_;
  ServiceCore& core_;
  const Authenticator& auth_;
};

}  // namespace comot::server
