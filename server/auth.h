// Bearer-token authentication, the same on both front ends. One shared secret (from a file or the
// COMOT_TOKEN environment variable) guards every mutating call; reads need it too unless the server
// was started with --allow-anonymous-reads. Health, readiness and metrics are always open.
//
// The token is compared in constant time and never appears in a log line, error message or
// metric: errors say only that a token was missing or wrong. Every refusal is logged at info with the
// method and the caller's address (issue 16), so an operator sees who keeps knocking.
#pragma once

#include <string>
#include <string_view>

#include <grpcpp/server_context.h>
#include <grpcpp/support/status.h>

#include "engine/common/status.h"

namespace comot::server {

// What a call does, which decides what it needs.
enum class Access {
  kOpen,    // health, readiness, metrics: never needs a token
  kRead,    // needs the token unless anonymous reads are allowed
  kMutate,  // always needs the token
};

// Who made a call, for the line a refused one leaves in the log: the method (its api_methods.h name,
// the same on both front ends) and the peer address as the transport reports it
// ("ipv4:127.0.0.1:53120" from gRPC). Either may be empty where a front end does not know it yet.
struct Caller {
  std::string_view method;
  std::string_view peer;
};

class Authenticator {
 public:
  // The token from `token_file` when given (surrounding whitespace trimmed; an empty file is an
  // error), else from COMOT_TOKEN, else none. Without a token every call that needs one is refused
  // with a message saying the server has no token configured.
  static Result<Authenticator> Load(const std::string& token_file, bool allow_anonymous_reads);

  Authenticator(std::string token, bool allow_anonymous_reads)
      : token_(std::move(token)), allow_anonymous_reads_(allow_anonymous_reads) {}

  bool has_token() const { return !token_.empty(); }
  bool allow_anonymous_reads() const { return allow_anonymous_reads_; }

  // Checks the value of an HTTP `Authorization` header (or gRPC `authorization` metadata), "" when
  // absent. OK, or UNAUTHENTICATED saying what is missing; a refusal is logged at info with `caller`
  // and the reason, never with the header.
  grpc::Status Check(Access access, std::string_view authorization, const Caller& caller = {}) const;

  // Check() on the `authorization` metadata of a gRPC call to `method`, logging the call's peer. Call
  // it first in every service method.
  grpc::Status Check(Access access, const grpc::ServerContextBase& context, std::string_view method = {}) const;

  // True when the call carries the right token: it counts against the token's stream limit, not
  // the anonymous one (stream_limits.h).
  bool PresentsToken(const grpc::ServerContextBase& context) const;

 private:
  // Check() without the log line.
  grpc::Status Verify(Access access, std::string_view authorization) const;

  std::string token_;
  bool allow_anonymous_reads_ = false;
};

// True when `a` equals `b`; its running time depends only on b's length, never on where the two
// differ, so response times do not leak how much of a guessed token was right.
bool ConstantTimeEquals(std::string_view a, std::string_view b);

}  // namespace comot::server
