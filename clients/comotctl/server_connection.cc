#include "clients/comotctl/server_connection.h"

#include <chrono>


namespace comot::cli {

const char kServerExitCodesHelp[] =
    "Exit codes: 0 success, 1 other errors, 2 bad configuration flags, 3 NOT_FOUND, 4 INVALID_ARGUMENT "
    "(also: the server rejected uploaded windows), 5 UNAUTHENTICATED (token missing or wrong), "
    "6 FAILED_PRECONDITION (e.g. no active library, no gateway connected), 7 UNAVAILABLE or DEADLINE_EXCEEDED "
    "(also: health not SERVING), 8 ALREADY_EXISTS, 9 watched job FAILED, 10 watched job CANCELLED, "
    "11 watched job INTERRUPTED (the server stopped).";

void AddConnectionOptions(CLI::App* command, ConnectionOptions& options) {
  CLI::Option_group* group = command->add_option_group("Server connection");
  group->add_option("--server", options.address, "comotd's gRPC address HOST:PORT")
      ->envname("COMOT_SERVER")
      ->capture_default_str();
  group->add_option("--token", options.token,
                    "Bearer token for comotd (prefer COMOT_TOKEN or --token-file: flags show in `ps`)")
      ->envname("COMOT_TOKEN");
  group->add_option("--token-file", options.token_file, "Read the token from this file (wins over --token)")
      ->check(CLI::ExistingFile);
  group->add_option("--tls-ca", options.tls_ca_file, "Connect with TLS, trusting this PEM CA certificate")
      ->check(CLI::ExistingFile);
  group->add_option("--timeout", options.timeout_seconds, "Deadline of each unary call, in seconds")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  group->add_option("--stream-timeout", options.stream_timeout_seconds,
                    "Deadline of streaming calls (job watch, telemetry upload), in seconds; 0: none")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
}

ServerConnection::ServerConnection(const ConnectionOptions& options)
    : options_(options),
      channel_(Require(contract::ClientChannel::Open({.address = options.address,
                                                      .token = options.token,
                                                      .token_file = options.token_file,
                                                      .tls_ca_file = options.tls_ca_file}),
                       "server connection")) {}

void ServerConnection::Prepare(grpc::ClientContext& context, CallLength length) const {
  channel_.Authorize(context);
  const double seconds = length == CallLength::kUnary ? options_.timeout_seconds : options_.stream_timeout_seconds;
  if (seconds > 0) {
    context.set_deadline(std::chrono::system_clock::now() +
                         std::chrono::duration_cast<std::chrono::system_clock::duration>(
                             std::chrono::duration<double>(seconds)));
  }
}

CommandError ServerError(const grpc::Status& status) {
  return CommandError("server: " + std::string(contract::StatusCodeName(status.error_code())) + ": " +
                          status.error_message(),
                      contract::ExitCodeFor(status.error_code()));
}

}  // namespace comot::cli
