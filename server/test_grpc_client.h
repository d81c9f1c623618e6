// Calling gRPC methods whose .proto files this build does not have — grpc.health.v1 and server
// reflection, which gRPC implements internally — with serialised messages, for the loopback tests.
#pragma once

#include <string>

#include <grpcpp/grpcpp.h>

namespace comot::server::testing {

// One request message in, one response message out, as protobuf wire bytes. Works for unary
// methods and for a single exchange on a streaming one (the reflection service). 5 s deadline.
grpc::Status GenericCall(const std::shared_ptr<grpc::Channel>& channel, const std::string& method, const std::string& request,
                         std::string* response);

}  // namespace comot::server::testing
