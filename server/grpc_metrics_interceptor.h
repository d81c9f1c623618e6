// Records every gRPC call in ServerMetrics — method, status code and duration, transport "grpc" —
// by intercepting it, so no service method has to remember to. Install with
// ServerBuilder::experimental().SetInterceptorCreators (GrpcServer does).
#pragma once

#include <grpcpp/support/server_interceptor.h>

#include "server/metrics.h"

namespace comot::server {

class MetricsInterceptorFactory : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  // `metrics` must outlive the server.
  explicit MetricsInterceptorFactory(ServerMetrics* metrics) : metrics_(metrics) {}

  grpc::experimental::Interceptor* CreateServerInterceptor(grpc::experimental::ServerRpcInfo* info) override;

 private:
  ServerMetrics* metrics_;
};

}  // namespace comot::server
