#include "server/server_options.h"

#include <arpa/inet.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <string_view>

namespace comot::server {
namespace {

constexpr std::array<std::string_view, 7> kLogLevels = {"trace", "debug", "info", "warn", "error", "critical", "off"};

bool IsPort(std::string_view text) {
  unsigned port = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), port);
  return error == std::errc() && end == text.data() + text.size() && port <= 65535;
}

// "host:port", "[v6]:port" or "unix:/path".
bool IsGrpcAddress(std::string_view address) {
  if (address.starts_with("unix:")) return address.size() > 5;
  const size_t colon = address.rfind(':');
  if (colon == std::string_view::npos || colon == 0) return false;
  const std::string_view host = address.substr(0, colon);
  if (host.front() == '[' && host.back() != ']') return false;
  return IsPort(address.substr(colon + 1));
}

bool IsIpv4Address(std::string_view address) {
  const size_t colon = address.rfind(':');
  if (colon == std::string_view::npos) return false;
  in_addr parsed{};
  return inet_pton(AF_INET, std::string(address.substr(0, colon)).c_str(), &parsed) == 1 &&
         IsPort(address.substr(colon + 1));
}

bool IsReadableFile(const std::string& path) {
  std::error_code error;
  return std::filesystem::is_regular_file(path, error) && ::access(path.c_str(), R_OK) == 0;
}

Status Bad(std::string_view flag, const std::string& problem) {
  return Status::InvalidArgument(std::string(flag) + ": " + problem);
}

// A duration flag given in (fractional) seconds.
void AddSecondsOption(CLI::App* app, const std::string& flag, std::chrono::milliseconds* value,
                      const std::string& description) {
  app->add_option_function<double>(
         flag, [value](double seconds) { *value = std::chrono::milliseconds(std::llround(seconds * 1000.0)); },
         description)
      ->check(CLI::PositiveNumber)
      ->default_str(std::to_string(std::chrono::duration<double>(*value).count()));
}

}  // namespace

void AddServerOptions(CLI::App* app, ServerOptions* options) {
  app->add_option("--grpc-listen", options->grpc_listen, "gRPC address, host:port or unix:/path")
      ->capture_default_str();
  app->add_option("--http-listen", options->http_listen, "HTTP/JSON address, IPv4 address:port")
      ->capture_default_str();
  app->add_option("--db", options->db_path, "SQLite database file (created if missing)")->capture_default_str();
  app->add_option("--data-dir", options->data_dir,
                  "directory of knowledge_base.json, comot_policy.json, presets.json (default: the "
                  "artefacts built into comotd)");
  app->add_option("--token-file", options->token_file,
                  "file holding the bearer token for mutating calls (default: $COMOT_TOKEN)");
  app->add_flag("--allow-anonymous-reads", options->allow_anonymous_reads,
                "serve read-only calls without a token");
  app->add_option("--tls-cert", options->tls_cert_file, "PEM certificate chain; with --tls-key enables TLS");
  app->add_option("--tls-key", options->tls_key_file, "PEM private key of --tls-cert");
  app->add_option("--log-level", options->log_level, "trace, debug, info, warn, error, critical or off")
      ->capture_default_str();
  app->add_option("--max-streams", options->streams.max_streams,
                  "long-lived gRPC calls (Connect, Upload, WatchJob, TuneLive) open at once with the token")
      ->capture_default_str();
  app->add_option("--max-anonymous-streams", options->streams.max_anonymous_streams,
                  "long-lived gRPC calls open at once without the token (with --allow-anonymous-reads)")
      ->capture_default_str();
  AddSecondsOption(app, "--stream-idle-timeout", &options->streams.idle_timeout,
                   "seconds a stream may keep the server waiting for the client's next message");
  AddSecondsOption(app, "--stream-max-duration", &options->streams.max_duration,
                   "seconds one Upload or TuneLive may last");
  app->add_option("--http-connections", options->http_connections,
                  "HTTP connections served at once (one civetweb thread each)")
      ->capture_default_str();
  AddSecondsOption(app, "--http-request-timeout", &options->http_request_timeout,
                   "seconds an HTTP request's head and body may take to arrive");
}

Status ValidateServerOptions(const ServerOptions& options) {
  if (!IsGrpcAddress(options.grpc_listen)) {
    return Bad("--grpc-listen", "'" + options.grpc_listen + "' is not host:port, [ipv6]:port or unix:/path");
  }
  if (!IsIpv4Address(options.http_listen)) {
    return Bad("--http-listen", "'" + options.http_listen +
                                    "' is not an IPv4 address and port such as 127.0.0.1:8080 (the HTTP "
                                    "front end has no IPv6)");
  }
  if (options.grpc_listen == options.http_listen && !options.http_listen.ends_with(":0")) {
    return Bad("--http-listen", "the same address as --grpc-listen");
  }
  if (options.db_path.empty()) return Bad("--db", "must name a file");
  if (!options.data_dir.empty()) {
    std::error_code error;
    if (!std::filesystem::is_directory(options.data_dir, error)) {
      return Bad("--data-dir", "'" + options.data_dir + "' is not a directory");
    }
  }
  if (!options.token_file.empty() && !IsReadableFile(options.token_file)) {
    return Bad("--token-file", "cannot read '" + options.token_file + "'");
  }
  if (options.tls_cert_file.empty() != options.tls_key_file.empty()) {
    return Bad(options.tls_key_file.empty() ? "--tls-key" : "--tls-cert",
               "TLS needs both --tls-cert and --tls-key");
  }
  if (!options.tls_cert_file.empty() && !IsReadableFile(options.tls_cert_file)) {
    return Bad("--tls-cert", "cannot read '" + options.tls_cert_file + "'");
  }
  if (!options.tls_key_file.empty() && !IsReadableFile(options.tls_key_file)) {
    return Bad("--tls-key", "cannot read '" + options.tls_key_file + "'");
  }
  if (options.streams.max_streams < 1) return Bad("--max-streams", "must be at least 1");
  if (options.streams.max_anonymous_streams < 0) return Bad("--max-anonymous-streams", "must not be negative");
  if (options.streams.idle_timeout.count() < 1) return Bad("--stream-idle-timeout", "must be at least 0.001 s");
  if (options.streams.max_duration.count() < 1) return Bad("--stream-max-duration", "must be at least 0.001 s");
  if (options.http_connections < 4 || options.http_connections > kMaxHttpConnections) {
    return Bad("--http-connections", "must be within [4, " + std::to_string(kMaxHttpConnections) + "]");
  }
  if (options.http_request_timeout.count() < 1) return Bad("--http-request-timeout", "must be at least 0.001 s");
  if (std::find(kLogLevels.begin(), kLogLevels.end(), options.log_level) == kLogLevels.end()) {
    return Bad("--log-level", "'" + options.log_level + "' is not one of trace, debug, info, warn, error, critical, off");
  }
  return Status::Ok();
}

}  // namespace comot::server
