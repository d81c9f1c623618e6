// GrpcServer: the gRPC front end. Serves the given services on one address with a thread pool sized
// to the machine, plus grpc.health.v1 and server reflection (so grpcurl and grpc_health_probe work
// without the .proto files), records every call in ServerMetrics, and uses TLS when a certificate
// and key are given.
//
// Synchronous services run each call on a thread of the pool; long streams (gateways, TuneLive,
// WatchJob) hold theirs for their lifetime, which is why the pool is several times the core count.
// When every thread is busy, new calls fail with RESOURCE_EXHAUSTED rather than queue unboundedly.
#pragma once

#include <chrono>
#include <memory>
#include <string>
#include <vector>

#include <grpcpp/grpcpp.h>

#include "engine/common/status.h"
#include "server/metrics.h"

namespace comot::server {

struct GrpcServerOptions {
  // "host:port", "[::1]:port" or "unix:/path"; port 0 picks a free one.
  std::string listen = "127.0.0.1:50051";
  // PEM files; both set: TLS only.
  std::string tls_cert_file;
  std::string tls_key_file;
  // Most threads serving calls at once; 0: 8 per core, at least 16.
  int threads = 0;
  // Largest message accepted, in bytes; the same limit as the HTTP body.
  int max_message_bytes = 16 << 20;
};

class GrpcServer {
 public:
  // Builds and starts the server. `services` and `metrics` must outlive it.
  static Result<std::unique_ptr<GrpcServer>> Start(const GrpcServerOptions& options,
                                                   const std::vector<grpc::Service*>& services,
                                                   ServerMetrics* metrics);

  ~GrpcServer();
  GrpcServer(const GrpcServer&) = delete;
  GrpcServer& operator=(const GrpcServer&) = delete;

  // The port actually listened on (useful after port 0); 0 for a unix socket.
  int port() const { return port_; }

  // What grpc.health.v1 answers for the server as a whole (service ""): SERVING after Start.
  void SetServing(bool serving);

  // Graceful stop: health turns NOT_SERVING, no new calls are accepted, calls in flight may finish
  // within `grace`, and whatever still runs then is cancelled (its ServerContext::IsCancelled()
  // turns true, so streaming handlers should check it). Returns when every call has ended.
  // Idempotent; the destructor calls it with no grace.
  void Shutdown(std::chrono::milliseconds grace);

 private:
  explicit GrpcServer(std::unique_ptr<grpc::Server> server, int port) : server_(std::move(server)), port_(port) {}

  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
};

}  // namespace comot::server
