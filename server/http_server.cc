#include "server/http_server.h"

#include <arpa/inet.h>
#include <civetweb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <thread>

#include <spdlog/spdlog.h>

#include "server/civetweb_tls.h"

namespace comot::server {
namespace {

enum class BodyRead { kComplete, kTooLarge, kTooSlow };

// Reads the whole body unless it exceeds `limit` bytes or is not in by `deadline` (the rest stays
// unread). civetweb's mg_read returns only once it has all it was asked for or a single wait
// exceeds its timeout, so a client trickling a byte at a time would hold one large read open for as
// long as it likes. Each read therefore asks for what the client's last read rate delivers in the
// time left (1 byte to 64 KiB, doubling while reads come back at once): a fast client soon reads in
// full chunks, a trickling one in single bytes, and the deadline is looked at between them.
BodyRead ReadBody(mg_connection* connection, size_t limit, std::chrono::steady_clock::time_point deadline,
                  std::string* body) {
  constexpr size_t kMaxChunk = 64 * 1024;
  char buffer[kMaxChunk];
  size_t chunk = 1;
  while (true) {
    const auto before = std::chrono::steady_clock::now();
    if (before > deadline) return BodyRead::kTooSlow;
    const int n = mg_read(connection, buffer, chunk);
    const auto after = std::chrono::steady_clock::now();
    if (n <= 0) return after > deadline ? BodyRead::kTooSlow : BodyRead::kComplete;
    if (body->size() + static_cast<size_t>(n) > limit) return BodyRead::kTooLarge;
    body->append(buffer, static_cast<size_t>(n));
    const double seconds = std::chrono::duration<double>(after - before).count();
    const double left = std::chrono::duration<double>(deadline - after).count();
    const double affordable = seconds > 0.0 ? static_cast<double>(n) / seconds * left : static_cast<double>(kMaxChunk);
    chunk = std::clamp(std::min(chunk * 2, static_cast<size_t>(std::max(1.0, affordable))), size_t{1}, kMaxChunk);
  }
}

void WriteResponse(mg_connection* connection, const HttpResponse& response) {
  mg_response_header_start(connection, response.status);
  mg_response_header_add(connection, "Content-Type", response.content_type.c_str(), -1);
  mg_response_header_add(connection, "Content-Length", std::to_string(response.body.size()).c_str(), -1);
  for (const auto& [name, value] : response.headers) {
    mg_response_header_add(connection, name.c_str(), value.c_str(), -1);
  }
  mg_response_header_send(connection);
  mg_write(connection, response.body.data(), response.body.size());
}

// Opens and at once closes a TCP connection to the server's own listening socket.
void Knock(const std::string& listen, int port) {
  std::string host = listen.substr(0, listen.rfind(':'));
  if (host.empty() || host == "0.0.0.0") host = "127.0.0.1";
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  if (inet_pton(AF_INET, host.c_str(), &address.sin_addr) != 1) return;
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return;
  (void)::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address));
  ::close(fd);
}

}  // namespace

Result<std::unique_ptr<HttpServer>> HttpServer::Start(const HttpServerOptions& options, HttpRouter router) {
  if (options.tls_cert_file.empty() != options.tls_key_file.empty()) {
    return Status::InvalidArgument("HTTPS needs both a certificate and a key file");
  }
  std::unique_ptr<HttpServer> server(new HttpServer(options, std::move(router)));
  const unsigned features = server->tls_ ? MG_FEATURES_TLS : 0;
  if (server->tls_) {
    if (Status prepared = PrepareCivetwebOpenSsl(); !prepared.ok()) return prepared;
  }
  server->library_initialised_ = true;
  if ((mg_init_library(features) & features) != features) {
    return Status::FailedPrecondition("civetweb could not load OpenSSL (libssl.so, libcrypto.so) for HTTPS");
  }

  const std::string threads = std::to_string(options.connections);
  const std::string timeout = std::to_string(options.request_timeout.count());
  const std::string ports = options.listen + (server->tls_ ? "s" : "");
  const char* configuration[] = {"listening_ports", ports.c_str(),
                                 "num_threads", threads.c_str(),
                                 // A client that stalls mid-request must not hold a thread for long.
                                 "request_timeout_ms", timeout.c_str(),
                                 "keep_alive_timeout_ms", timeout.c_str(),
                                 "enable_keep_alive", "yes",
                                 // Without it Nagle's algorithm and the client's delayed ACK hold every
                                 // keep-alive reply ~40 ms (92 requests/s instead of ~3 700).
                                 "tcp_nodelay", "1",
                                 nullptr};
  mg_callbacks callbacks{};
  callbacks.log_message = &HttpServer::LogMessage;
  if (server->tls_) callbacks.init_ssl = &HttpServer::InitSsl;
  mg_init_data init{&callbacks, server.get(), configuration};
  unsigned error_code = 0;
  char error_text[256] = "";
  mg_error_data error{&error_code, error_text, sizeof(error_text)};
  server->context_ = mg_start2(&init, &error);
  if (server->context_ == nullptr) {
    const std::string reason = !server->tls_error_.empty() ? server->tls_error_ : std::string(error_text);
    return Status::InvalidArgument("HTTP front end cannot serve on " + options.listen + ": " + reason);
  }
  mg_set_request_handler(server->context_, "/", &HttpServer::HandleRequest, server.get());
  mg_server_port port{};
  if (mg_get_server_ports(server->context_, 1, &port) != 1) {
    return Status::Internal("civetweb reports no listening port for " + options.listen);
  }
  server->port_ = port.port;
  return server;
}

HttpServer::~HttpServer() { Stop(); }

void HttpServer::Stop() {
  if (context_ != nullptr) {
    // civetweb's acceptor looks at the stop flag only between polls of its listening socket, every
    // 2 s; a connection ends the poll, so knocking until mg_stop returns makes stopping immediate.
    std::atomic<bool> stopped = false;
    std::thread knocker([&] {
      while (!stopped) {
        Knock(options_.listen, port_);
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    });
    mg_stop(context_);
    stopped = true;
    knocker.join();
    context_ = nullptr;
  }
  if (library_initialised_) {
    mg_exit_library();
    library_initialised_ = false;
  }
}

int HttpServer::HandleRequest(mg_connection* connection, void* data) {
  const auto start = std::chrono::steady_clock::now();
  auto* server = static_cast<HttpServer*>(data);
  const mg_request_info* info = mg_get_request_info(connection);
  HttpRequest request;
  request.method = info->request_method != nullptr ? info->request_method : "";
  request.path = info->local_uri_raw != nullptr ? info->local_uri_raw : "";
  request.query = info->query_string != nullptr ? info->query_string : "";
  if (const char* authorization = mg_get_header(connection, "Authorization")) request.authorization = authorization;
  request.peer = std::string(info->remote_addr) + ":" + std::to_string(info->remote_port);

  // The token, the route and the method are checked before a byte of the body is read.
  const bool has_body = info->content_length != 0;  // -1: chunked or until close
  if (std::optional<HttpResponse> refused = server->router_.RefuseBeforeBody(request)) {
    // The unread body would otherwise be taken for the next request.
    if (has_body) mg_disable_connection_keep_alive(connection);
    WriteResponse(connection, *refused);
    return refused->status;
  }
  const size_t limit = server->options_.max_body_bytes;
  BodyRead body = BodyRead::kTooLarge;
  if (!(info->content_length > 0 && static_cast<unsigned long long>(info->content_length) > limit)) {
    body = ReadBody(connection, limit, start + server->options_.request_timeout, &request.body);
  }
  if (body == BodyRead::kTooSlow) {
    mg_disable_connection_keep_alive(connection);
    const HttpResponse late = ErrorResponse(
        grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                     "the request body did not arrive within " +
                         std::to_string(server->options_.request_timeout.count()) + " ms (--http-request-timeout)"),
        408);
    WriteResponse(connection, late);
    return late.status;
  }
  if (body == BodyRead::kTooLarge) {
    request.body.clear();
    request.body_limit_exceeded = limit;
    mg_disable_connection_keep_alive(connection);
  }

  const HttpResponse response = server->router_.Handle(request);
  WriteResponse(connection, response);
  const std::chrono::duration<double, std::milli> elapsed = std::chrono::steady_clock::now() - start;
  spdlog::debug("HTTP {} {} -> {} in {:.2f} ms", request.method, request.path, response.status, elapsed.count());
  return response.status;
}

int HttpServer::InitSsl(void* ssl_ctx, void* data) {
  auto* server = static_cast<HttpServer*>(data);
  const Status configured = ConfigureTlsContext(ssl_ctx, server->options_.tls_cert_file, server->options_.tls_key_file);
  if (!configured.ok()) {
    server->tls_error_ = configured.message();
    return -1;
  }
  return 1;  // civetweb's own certificate set-up is not needed
}

int HttpServer::LogMessage(const mg_connection*, const char* message) {
  spdlog::warn("civetweb: {}", message);
  return 1;  // logged; civetweb prints nothing itself
}

}  // namespace comot::server
