// comot.v1.TuningService over gRPC: Tune through the TuningApi handler its HTTP twin calls too, and
// TuneLive, a session of LiveTuning (live_tuning.h) whose robots are at the other end of the stream:
// a callback reactor (stream_reactor.h) whose session runs on a thread of its own — the engine's loop
// waits on the robots step by step — bounded by the stream limits and ended by their time limits.
#pragma once

#include "comot/v1/tuning.grpc.pb.h"
#include "server/auth.h"
#include "server/stream_reactor.h"
#include "server/core/core_observer.h"
#include "server/core/service_core.h"
#include "server/tuning_api.h"

namespace comot::server {

class TuningService final : public v1::TuningService::WithRawCallbackMethod_TuneLive<v1::TuningService::Service> {
 public:
  TuningService(TuningApi& api, ServiceCore& core, CoreObserver& observer, const Authenticator& auth,
                StreamRuntime& streams)
      : api_(api), core_(core), observer_(observer), auth_(auth), streams_(streams) {}

  grpc::Status Tune(grpc::ServerContext* context, const v1::TuneRequest* request, v1::TuneResponse* response) override;
  grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* TuneLive(grpc::CallbackServerContext* context) override;

 private:
  TuningApi& api_;
  ServiceCore& core_;
  CoreObserver& observer_;
  const Authenticator& auth_;
  StreamRuntime& streams_;
};

}  // namespace comot::server
