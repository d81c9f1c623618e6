// Unary calls whose request bytes are not a protobuf message of the method's type get
// INVALID_ARGUMENT saying so. gRPC itself answers them INTERNAL with an empty message (its parser
// reports proto3 messages' "initialization errors", of which there are none), which tells a client
// neither that the fault is its own nor what it was (issue 16). Streaming calls parse their own
// messages (stream_reactor.h). Install it before the metrics interceptor so the metrics count the
// answer the client gets.
#pragma once

#include <grpcpp/support/server_interceptor.h>

namespace comot::server {

class PayloadInterceptorFactory : public grpc::experimental::ServerInterceptorFactoryInterface {
 public:
  grpc::experimental::Interceptor* CreateServerInterceptor(grpc::experimental::ServerRpcInfo* info) override;
};

}  // namespace comot::server
