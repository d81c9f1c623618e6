// comot.v1.GatewayService over gRPC: the stream a gateway keeps open while it drives robots.
//
// The gateway registers (GatewayHub::Register) and is told the highest sequence the server holds of
// it; from then on the stream — a callback reactor (stream_reactor.h), holding no thread of its own —
// sends the run jobs the core's GatewayHub hands this session (a growth job asking for "this
// configuration for 60 s"), looked for on each of the ticker's turns; reads what the gateway sends,
// as far ahead of the store as kMaxReceived; and stores it on the work pool, one batch at a time and
// in arrival order: telemetry windows by the TelemetryService's rules,
// those that arrived together in one transaction (a group commit), each acknowledged as soon as it
// is stored, and the RunResult that ends a run, whereupon the run's windows — the sequences the
// result names, as received on this connection — become the run's frames for the waiting job.
#pragma once

#include "comot/v1/gateway.grpc.pb.h"
#include "server/auth.h"
#include "server/stream_reactor.h"
#include "server/core/service_core.h"
#include "server/gateway_api.h"
#include "server/telemetry_api.h"

namespace comot::server {

class GatewayService final : public v1::GatewayService::WithRawCallbackMethod_Connect<v1::GatewayService::Service> {
 public:
  GatewayService(ServiceCore& core, GatewayApi& api, TelemetryApi& telemetry, const Authenticator& auth,
                 StreamRuntime& streams)
      : core_(core), api_(api), telemetry_(telemetry), auth_(auth), streams_(streams) {}

  grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* Connect(grpc::CallbackServerContext* context) override;
  grpc::Status ListGateways(grpc::ServerContext* context, const v1::ListGatewaysRequest* request,
                            v1::ListGatewaysResponse* response) override;

 private:
  ServiceCore& core_;
  GatewayApi& api_;
  TelemetryApi& telemetry_;
  const Authenticator& auth_;
  StreamRuntime& streams_;
};

}  // namespace comot::server
