// JobService's unary calls over the core's JobRunner, without gRPC (shared with their HTTP twins).
// WatchJob is a stream and lives in job_service.h.
#pragma once

#include <grpcpp/support/status.h>

#include "comot/v1/jobs.pb.h"
#include "server/core/service_core.h"

namespace comot::server {

class JobApi {
 public:
  explicit JobApi(ServiceCore& core) : core_(core) {}

  grpc::Status GetJob(const v1::GetJobRequest& request, v1::Job* response);
  grpc::Status ListJobs(const v1::ListJobsRequest& request, v1::ListJobsResponse* response);
  grpc::Status CancelJob(const v1::CancelJobRequest& request, v1::Job* response);

 private:
  ServiceCore& core_;
};

}  // namespace comot::server
