#include "server/operational_routes.h"

#include <utility>

namespace comot::server {

std::vector<Route> OperationalRoutes(const ServerMetrics* metrics, std::function<bool()> ready) {
  std::vector<Route> routes;
  routes.push_back({"GET", "/healthz", Access::kOpen, "healthz", [](const RouteRequest&) {
                      HttpResponse response;
                      response.body = R"({"status":"ok"})";
                      return response;
                    }});
  routes.push_back({"GET", "/readyz", Access::kOpen, "readyz", [ready = std::move(ready)](const RouteRequest&) {
                      if (!ready()) {
                        return ErrorResponse(grpc::Status(grpc::StatusCode::UNAVAILABLE, "not ready"));
                      }
                      HttpResponse response;
                      response.body = R"({"status":"ready"})";
                      return response;
                    }});
  routes.push_back({"GET", "/metrics", Access::kOpen, "metrics", [metrics](const RouteRequest&) {
                      HttpResponse response;
                      response.content_type = "text/plain; version=0.0.4; charset=utf-8";
                      response.body = metrics->Serialize();
                      return response;
                    }});
  return routes;
}

}  // namespace comot::server
