// HttpServer: the HTTP/JSON front end on civetweb. It turns each request into an HttpRequest, hands
// it to the HttpRouter and writes the answer back; everything else (routes, auth, JSON, metrics) is
// the router's. Serves HTTPS when a certificate and key are given.
//
// Requests are handled on civetweb's worker threads; an open keep-alive connection holds one, so
// there are several per core.
#pragma once

#include <cstddef>
#include <chrono>
#include <memory>
#include <string>

#include "engine/common/status.h"
#include "server/http_router.h"

struct mg_connection;
struct mg_context;

namespace comot::server {

struct HttpServerOptions {
  // IPv4 address and port ("127.0.0.1:8080", "0.0.0.0:8080"); port 0 picks a free one. This
  // civetweb build has no IPv6.
  std::string listen = "127.0.0.1:8080";
  // PEM files; both set: HTTPS only.
  std::string tls_cert_file;
  std::string tls_key_file;
  // Connections served at once: civetweb gives each open connection one of its threads, an idle or
  // slow one too, until a deadline ends it — so this many slow clients are needed to delay anyone,
  // and each costs a thread's memory (README, "Figures": RSS).
  int connections = 1100;
  // How long a request's head, and then its body, may take to arrive, and how long an idle
  // keep-alive connection stays open: past it the connection is closed (408 for a late body).
  std::chrono::milliseconds request_timeout{10'000};
  // Longer bodies are refused with 413 unread (and the connection closed).
  size_t max_body_bytes = 16 << 20;
};

class HttpServer {
 public:
  // Listens and serves until Stop(). Errors name what failed: the address, the TLS files, or
  // civetweb's own message.
  static Result<std::unique_ptr<HttpServer>> Start(const HttpServerOptions& options, HttpRouter router);

  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // The port actually listened on (useful after port 0).
  int port() const { return port_; }
  bool tls() const { return tls_; }

  // Stops accepting connections and returns once the requests in flight have been answered.
  // Idempotent; the destructor calls it.
  void Stop();

 private:
  HttpServer(const HttpServerOptions& options, HttpRouter router)
      : options_(options), router_(std::move(router)), tls_(!options.tls_cert_file.empty()) {}

  static int HandleRequest(mg_connection* connection, void* server);
  static int InitSsl(void* ssl_ctx, void* server);
  static int LogMessage(const mg_connection* connection, const char* message);

  HttpServerOptions options_;
  HttpRouter router_;
  bool tls_;
  mg_context* context_ = nullptr;
  int port_ = 0;
  bool library_initialised_ = false;
  std::string tls_error_;  // why InitSsl refused, for Start's error
};

}  // namespace comot::server
