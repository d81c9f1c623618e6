// How a client reaches comotd: a gRPC channel, plain or TLS, and the bearer token every call that
// mutates carries ("authorization: Bearer <token>", server/auth.h). comotctl and comot-gateway
// connect the same way, so a token file or CA that works for one works for the other.
#pragma once

#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "engine/common/status.h"

namespace comot::contract {

struct ChannelOptions {
  std::string address = "127.0.0.1:50051";  // HOST:PORT of comotd's gRPC listener
  std::string token;                        // used when token_file is empty
  std::string token_file;                   // read by contract/token_file.h
  std::string tls_ca_file;                  // PEM CA to trust; empty: plain text
};

class ClientChannel {
 public:
  // INVALID_ARGUMENT naming the file when the token file or CA cannot be read or the token file is
  // empty. Connecting is lazy: an unreachable server shows up as UNAVAILABLE on the first call.
  static Result<ClientChannel> Open(const ChannelOptions& options);

  const std::shared_ptr<grpc::Channel>& channel() const { return channel_; }
  const std::string& address() const { return address_; }

  // Attaches the token, when there is one.
  void Authorize(grpc::ClientContext& context) const;

 private:
  std::string address_;
  std::string authorization_;  // "Bearer <token>", or empty without a token
  std::shared_ptr<grpc::Channel> channel_;
};

}  // namespace comot::contract
