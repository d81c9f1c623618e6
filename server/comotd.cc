#include "server/comotd.h"

#include <filesystem>
#include <optional>

#include <spdlog/spdlog.h>

#include "server/http_routes.h"
#include "server/operational_routes.h"
#include "server/ui/ui_routes.h"

namespace comot::server {
namespace {

constexpr int kStreamWorkThreads = 4;

// The address as listened, with the port the system chose when the flag said 0.
std::string BoundAddress(const std::string& listen, int port) {
  if (listen.starts_with("unix:")) return listen;
  return listen.substr(0, listen.rfind(':') + 1) + std::to_string(port);
}

}  // namespace

Comotd::Comotd(Authenticator auth, std::unique_ptr<Store> store)
    : metrics_(COMOT_VERSION), auth_(std::move(auth)), store_(std::move(store)) {}

Comotd::~Comotd() { Shutdown(std::chrono::milliseconds(0)); }

Result<std::unique_ptr<Comotd>> Comotd::Start(const ServerOptions& options, GatewayHubOptions gateways) {
  Result<Authenticator> auth = Authenticator::Load(options.token_file, options.allow_anonymous_reads);
  if (!auth.ok()) return auth.status();
  if (!auth->has_token()) {
    spdlog::warn("no token configured (--token-file or COMOT_TOKEN): every call that needs one is refused");
  }
  Result<ServerArtefacts> artefacts = ServerArtefacts::Load(
      options.data_dir.empty() ? std::nullopt : std::optional<std::filesystem::path>(options.data_dir));
  if (!artefacts.ok()) return artefacts.status();
  spdlog::info("artefacts: {}", options.data_dir.empty() ? "built into comotd" : "from " + options.data_dir);
  Result<std::unique_ptr<Store>> store = Store::Open(options.db_path);
  if (!store.ok()) return store.status();
  spdlog::info("database: {}", options.db_path);

  std::unique_ptr<Comotd> server(new Comotd(std::move(*auth), std::move(*store)));
  COMOT_RETURN_IF_ERROR(server->StartCore(std::move(*artefacts), gateways, options.streams));
  COMOT_RETURN_IF_ERROR(server->StartFrontEnds(options));
  server->ready_ = true;
  return server;
}

Status Comotd::StartCore(ServerArtefacts artefacts, GatewayHubOptions gateways, const StreamLimitOptions& streams) {
  ServiceCoreOptions core_options;
  core_options.gateways = gateways;
  core_options.observer = &observer_;
  Result<std::unique_ptr<ServiceCore>> core = ServiceCore::Start(*store_, std::move(artefacts), core_options);
  if (!core.ok()) return core.status();
  core_ = std::move(*core);
  COMOT_RETURN_IF_ERROR(observer_.Seed(*core_));
  metrics_.SetBeforeScrape([this] {
    if (streams_) {
      metrics_.SetStreamsOpen("token", static_cast<uint64_t>(streams_->limits.open(false)));
      metrics_.SetStreamsOpen("anonymous", static_cast<uint64_t>(streams_->limits.open(true)));
    }
    Result<std::vector<PlatformInfo>> platforms = core_->platforms().ListPlatforms();
    if (!platforms.ok()) return;  // the store's trouble shows in the calls that need it
    for (const PlatformInfo& platform : *platforms) {
      metrics_.SetGatewaysConnected(platform.description.name, core_->gateways().CountGateways(platform.description.name));
    }
  });

  library_api_ = std::make_unique<LibraryApi>(*core_);
  telemetry_api_ = std::make_unique<TelemetryApi>(*core_, observer_);
  tuning_api_ = std::make_unique<TuningApi>(*core_);
  job_api_ = std::make_unique<JobApi>(*core_);
  gateway_api_ = std::make_unique<GatewayApi>(*core_);
  // Stores block on the disk, and SQLite takes one writer at a time: a few threads keep it busy.
  streams_ = std::make_unique<StreamRuntime>(streams, kStreamWorkThreads);
  library_service_ = std::make_unique<LibraryService>(*library_api_, auth_);
  telemetry_service_ = std::make_unique<TelemetryService>(*telemetry_api_, auth_, *streams_);
  tuning_service_ = std::make_unique<TuningService>(*tuning_api_, *core_, observer_, auth_, *streams_);
  job_service_ = std::make_unique<JobService>(*job_api_, *core_, auth_, *streams_);
  gateway_service_ = std::make_unique<GatewayService>(*core_, *gateway_api_, *telemetry_api_, auth_, *streams_);
  return Status::Ok();
}

Status Comotd::StartFrontEnds(const ServerOptions& options) {
  GrpcServerOptions grpc_options;
  grpc_options.listen = options.grpc_listen;
  grpc_options.tls_cert_file = options.tls_cert_file;
  grpc_options.tls_key_file = options.tls_key_file;
  Result<std::unique_ptr<GrpcServer>> grpc =
      GrpcServer::Start(grpc_options,
                        {library_service_.get(), telemetry_service_.get(), tuning_service_.get(), job_service_.get(),
                         gateway_service_.get()},
                        &metrics_);
  if (!grpc.ok()) return grpc.status();
  grpc_ = std::move(*grpc);
  grpc_address_ = BoundAddress(options.grpc_listen, grpc_->port());

  std::vector<Route> routes = OperationalRoutes(&metrics_, [this] { return ready_.load(); });
  for (Route& route : ApiRoutes({*library_api_, *telemetry_api_, *tuning_api_, *job_api_, *gateway_api_})) {
    routes.push_back(std::move(route));
  }
  for (Route& route : UiRoutes()) routes.push_back(std::move(route));
  Result<HttpRouter> router = HttpRouter::Create(std::move(routes), &auth_, &metrics_);
  if (!router.ok()) return router.status();
  HttpServerOptions http_options;
  http_options.listen = options.http_listen;
  http_options.connections = options.http_connections;
  http_options.request_timeout = options.http_request_timeout;
  http_options.tls_cert_file = options.tls_cert_file;
  http_options.tls_key_file = options.tls_key_file;
  Result<std::unique_ptr<HttpServer>> http = HttpServer::Start(http_options, std::move(*router));
  if (!http.ok()) return http.status();
  http_ = std::move(*http);
  http_address_ = (http_->tls() ? "https://" : "http://") + BoundAddress(options.http_listen, http_->port());
  return Status::Ok();
}

void Comotd::Shutdown(std::chrono::milliseconds grace) {
  ready_ = false;
  if (grpc_) grpc_->SetServing(false);
  if (http_) http_->Stop();
  if (core_) core_->Shutdown();
  if (grpc_) grpc_->Shutdown(grace);
  // Every call has ended; what the streams posted last (a final store) runs before the core goes.
  streams_.reset();
}

}  // namespace comot::server
