// GET /healthz on a connection of its own, as a load balancer's health check asks: OK for 200,
// otherwise what came back (or why nothing did).
#pragma once

#include "engine/common/status.h"

namespace comot::reliability {

Status GetHealthz(int http_port);

}  // namespace comot::reliability
