// comotd's command line: where it listens, where its data lives, how it authenticates and logs.
// Parsing is CLI11's; ValidateServerOptions then checks what CLI11 cannot (address forms, file
// pairs, readable files) and names the offending flag.
#pragma once

#include <chrono>
#include <string>

#include <CLI/CLI.hpp>

#include "engine/common/status.h"
#include "server/stream_limits.h"

namespace comot::server {

inline constexpr int kDefaultHttpConnections = 1100;
inline constexpr int kMaxHttpConnections = 16384;
inline constexpr std::chrono::milliseconds kDefaultHttpRequestTimeout{10'000};

struct ServerOptions {
  // gRPC: "host:port" (IPv6 as "[::1]:50051") or "unix:/path"; port 0 picks a free one.
  std::string grpc_listen = "127.0.0.1:50051";
  // HTTP/JSON: IPv4 "address:port" (civetweb here has no IPv6).
  std::string http_listen = "127.0.0.1:8080";
  // The SQLite database file; created on first start.
  std::string db_path = "./var/comot.db";
  // Directory with knowledge_base.json, comot_policy.json and presets.json to use instead of the
  // artefacts compiled into the binary; empty: the compiled-in ones.
  std::string data_dir;
  // File holding the bearer token; empty: the COMOT_TOKEN environment variable.
  std::string token_file;
  bool allow_anonymous_reads = false;
  // PEM certificate chain and private key; both given: TLS on both front ends.
  std::string tls_cert_file;
  std::string tls_key_file;
  // trace, debug, info, warn, error, critical or off.
  std::string log_level = "info";
  // Long-lived gRPC calls: how many at once and how long (stream_limits.h).
  StreamLimitOptions streams;
  // HTTP: connections served at once (each holds one of civetweb's threads while open: an idle or
  // slow one too, until its deadline) and the time a request's head and body may take to arrive.
  int http_connections = kDefaultHttpConnections;
  std::chrono::milliseconds http_request_timeout{kDefaultHttpRequestTimeout};

  bool tls() const { return !tls_cert_file.empty(); }
};

// Declares the flags on `app`, bound to `options` (whose current values are the defaults shown by
// --help).
void AddServerOptions(CLI::App* app, ServerOptions* options);

// INVALID_ARGUMENT naming the first bad flag, e.g. "--http-listen: '[::1]:8080' is not an IPv4
// address and port".
Status ValidateServerOptions(const ServerOptions& options);

}  // namespace comot::server
