// comot.v1.TuningService over gRPC: Tune through the TuningApi handler its HTTP twin calls too, and
// TuneLive, a session of LiveTuning (live_tuning.h) whose robots are at the other end of the stream.
#pragma once

#include "comot/v1/tuning.grpc.pb.h"
#include "server/auth.h"
#include "server/core/core_observer.h"
#include "server/core/service_core.h"
#include "server/tuning_api.h"

namespace comot::server {

class TuningService final : public v1::TuningService::Service {
 public:
  TuningService(TuningApi& api, ServiceCore& core, CoreObserver& observer, const Authenticator& auth)
      : api_(api), core_(core), observer_(observer), auth_(auth) {}

  grpc::Status Tune(grpc::ServerContext* context, const v1::TuneRequest* request, v1::TuneResponse* response) override;
  grpc::Status TuneLive(grpc::ServerContext* context,
                        grpc::ServerReaderWriter<v1::TuneLiveServerMessage, v1::TuneLiveClientMessage>* stream) override;

 private:
  TuningApi& api_;
  ServiceCore& core_;
  CoreObserver& observer_;
  const Authenticator& auth_;
};

}  // namespace comot::server
