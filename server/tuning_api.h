// TuningService's unary Tune over the core's LibraryTuner, without gRPC (shared with its HTTP twin).
// TuneLive is a stream and lives in tuning_service.h over live_tuning.h.
#pragma once

#include <grpcpp/support/status.h>

#include "comot/v1/tuning.pb.h"
#include "server/core/service_core.h"

namespace comot::server {

class TuningApi {
 public:
  explicit TuningApi(ServiceCore& core) : core_(core) {}

  grpc::Status Tune(const v1::TuneRequest& request, v1::TuneResponse* response);

 private:
  ServiceCore& core_;
};

}  // namespace comot::server
