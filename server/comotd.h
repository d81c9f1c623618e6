// Comotd: the whole server assembled — store, artefacts, service core, the five comot.v1 services
// on gRPC and their HTTP/JSON twins — with its ordered start and stop. comotd_main.cc runs one per
// process; the integration tests run it in-process too, on loopback ports and temporary databases.
//
// Start: open (or create) the database, load the artefacts (embedded, or --data-dir), start the core
// (first start seeds the robot platforms), seed the state gauges, then gRPC and HTTP; ready once both
// listen.
//
// Shutdown, in the order that loses nothing: not ready (health NOT_SERVING, /readyz 503) → HTTP
// stops after answering what is in flight → the core cancels running jobs (each keeps the iterations
// it stored; they end INTERRUPTED) and disconnects gateways, which ends their Connect and WatchJob
// streams → gRPC lets the calls still in flight (uploads, live tuning) finish within the grace period
// and cancels the rest → the streams' last work runs → the core and then the store close (on
// destruction), after the last transaction.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <string>

#include "engine/common/status.h"
#include "server/auth.h"
#include "server/core/service_core.h"
#include "server/gateway_service.h"
#include "server/grpc_server.h"
#include "server/http_server.h"
#include "server/job_api.h"
#include "server/job_service.h"
#include "server/library_api.h"
#include "server/library_service.h"
#include "server/metrics.h"
#include "server/metrics_observer.h"
#include "server/server_options.h"
#include "server/stream_reactor.h"
#include "server/telemetry_api.h"
#include "server/telemetry_service.h"
#include "server/tuning_api.h"
#include "server/tuning_service.h"
#include "storage/store.h"

namespace comot::server {

class Comotd {
 public:
  // `options` as validated by ValidateServerOptions; `gateways` lets tests shorten run timeouts.
  static Result<std::unique_ptr<Comotd>> Start(const ServerOptions& options, GatewayHubOptions gateways = {});

  Comotd(const Comotd&) = delete;
  Comotd& operator=(const Comotd&) = delete;
  ~Comotd();  // Shutdown with no grace

  // Where the front ends listen, with the ports actually bound ("127.0.0.1:50051", "http://…").
  const std::string& grpc_address() const { return grpc_address_; }
  const std::string& http_address() const { return http_address_; }
  int http_port() const { return http_->port(); }

  // Stops serving in the order above; the core and the store close when the object is destroyed.
  // Idempotent.
  void Shutdown(std::chrono::milliseconds grace);

 private:
  Comotd(Authenticator auth, std::unique_ptr<Store> store);
  Status StartCore(ServerArtefacts artefacts, GatewayHubOptions gateways, const StreamLimitOptions& streams);
  Status StartFrontEnds(const ServerOptions& options);

  ServerMetrics metrics_;
  MetricsObserver observer_{metrics_};
  const Authenticator auth_;
  std::unique_ptr<Store> store_;
  std::unique_ptr<ServiceCore> core_;

  // Transport-free handlers, then the gRPC services over them (the HTTP routes hold references to
  // the handlers).
  std::unique_ptr<LibraryApi> library_api_;
  std::unique_ptr<TelemetryApi> telemetry_api_;
  std::unique_ptr<TuningApi> tuning_api_;
  std::unique_ptr<JobApi> job_api_;
  std::unique_ptr<GatewayApi> gateway_api_;
  std::unique_ptr<StreamRuntime> streams_;  // the long-lived calls' limits, ticker and work pool
  std::unique_ptr<LibraryService> library_service_;
  std::unique_ptr<TelemetryService> telemetry_service_;
  std::unique_ptr<TuningService> tuning_service_;
  std::unique_ptr<JobService> job_service_;
  std::unique_ptr<GatewayService> gateway_service_;

  std::unique_ptr<GrpcServer> grpc_;
  std::unique_ptr<HttpServer> http_;
  std::string grpc_address_;
  std::string http_address_;
  std::atomic<bool> ready_{false};
};

}  // namespace comot::server
