#include "clients/comotctl/server_connection.h"

#include <chrono>


namespace comot::cli {

const char kServerExitCodesHelp[] =
    "Exit codes: 0 success, 1 other errors, 2 bad configuration flags, 3 NOT_FOUND, 4 INVALID_ARGUMENT "
    "(also: the server rejected uploaded windows), 5 UNAUTHENTICATED (token missing or wrong), "
    "6 FAILED_PRECONDITION (e.g. no active library, no gateway connected), 7 UNAVAILABLE or DEADLINE_EXCEEDED "
    "(also: health not SERVING), 8 ALREADY_EXISTS, 9 watched job FAILED, 10 watched job CANCELLED.";

namespace {

std::string Trimmed(const std::string& text) {
  const char* blank = " \t\r\n";
  const size_t first = text.find_first_not_of(blank);
  if (first == std::string::npos) return "";
  return text.substr(first, text.find_last_not_of(blank) - first + 1);
}

std::shared_ptr<grpc::ChannelCredentials> Credentials(const ConnectionOptions& options) {
  if (options.tls_ca_file.empty()) return grpc::InsecureChannelCredentials();
  grpc::SslCredentialsOptions ssl;
  ssl.pem_root_certs = ReadFile(options.tls_ca_file);
  return grpc::SslCredentials(ssl);
}

}  // namespace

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

ServerConnection::ServerConnection(const ConnectionOptions& options) : options_(options) {
  std::string token = options.token;
  if (!options.token_file.empty()) {
    token = Trimmed(ReadFile(options.token_file));
    if (token.empty()) throw CommandError("--token-file " + options.token_file + " is empty");
  }
  if (!token.empty()) authorization_ = "Bearer " + token;
  channel_ = grpc::CreateChannel(options.address, Credentials(options));
}

void ServerConnection::Prepare(grpc::ClientContext& context, CallLength length) const {
  if (!authorization_.empty()) context.AddMetadata("authorization", authorization_);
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
