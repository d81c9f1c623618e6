// How `comotctl server ...` reaches comotd: the channel (plain or TLS), the bearer token, per-call
// deadlines, and the mapping of a failed call's gRPC status to a CommandError that carries the
// server's own message and an exit code per class of error, so scripts can tell "no such platform"
// from "server down" without parsing text.
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <grpcpp/grpcpp.h>

#include "clients/comotctl/cli_support.h"
#include "contract/client_channel.h"
#include "contract/status_codes.h"

namespace comot::cli {

// Exit codes of the server commands beyond the contract's (contract/status_codes.h: one per class of
// server error); CLI11's own parse errors keep their codes (105 and up).
namespace server_exit {
inline constexpr int kJobFailed = 9;      // a watched job ended FAILED
inline constexpr int kJobCancelled = 10;  // a watched job ended CANCELLED
inline constexpr int kJobInterrupted = 11;  // a watched job ended INTERRUPTED (the server stopped)
}  // namespace server_exit

// The --help footer that documents the codes above.
extern const char kServerExitCodesHelp[];

struct ConnectionOptions {
  std::string address = "127.0.0.1:50051";
  std::string token;
  std::string token_file;
  std::string tls_ca_file;
  double timeout_seconds = 30.0;
  double stream_timeout_seconds = 3600.0;
};

// Declares --server, --token, --token-file, --tls-ca, --timeout and --stream-timeout (with their
// environment defaults) on `command`.
void AddConnectionOptions(CLI::App* command, ConnectionOptions& options);

// Unary calls answer within --timeout; streams (job watches, uploads) may take --stream-timeout.
enum class CallLength { kUnary, kStream };

class ServerConnection {
 public:
  // Reads the token file and CA file; throws CommandError when one cannot be read. Connecting is
  // lazy: an unreachable server shows up as UNAVAILABLE on the first call.
  explicit ServerConnection(const ConnectionOptions& options);

  const std::shared_ptr<grpc::Channel>& channel() const { return channel_.channel(); }

  // Attaches the token (when there is one) and the deadline for a call of `length`.
  void Prepare(grpc::ClientContext& context, CallLength length) const;

 private:
  ConnectionOptions options_;
  contract::ClientChannel channel_;
};

// "server: NOT_FOUND: <the server's message>", with contract::ExitCodeFor(code).
CommandError ServerError(const grpc::Status& status);

}  // namespace comot::cli
