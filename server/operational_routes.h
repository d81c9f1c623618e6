// The routes every comotd HTTP front end serves besides the API, all open (Access::kOpen) so
// probes and scrapers need no token:
//   GET /healthz  200 while the process serves requests at all (liveness)
//   GET /readyz   200 when `ready()` says the server can do its work, else 503 (readiness)
//   GET /metrics  the Prometheus text exposition of ServerMetrics
// None of them reveals a token, a robot or a request's content.
#pragma once

#include <functional>
#include <vector>

#include "server/http_router.h"
#include "server/metrics.h"

namespace comot::server {

// `metrics` must outlive the routes; `ready` is called on every /readyz and must be thread-safe.
std::vector<Route> OperationalRoutes(const ServerMetrics* metrics, std::function<bool()> ready);

}  // namespace comot::server
