// proto/comot/v1/gateway.proto ↔ the core's GatewayHub types.
#pragma once

#include "comot/v1/gateway.pb.h"
#include "server/core/gateway_hub.h"

namespace comot::server {

GatewayRegistration RegistrationFromProto(const v1::Register& registration);

// The hub's runs start from a fresh placement, in ten-tick windows, and are of no stored behaviour
// yet (growth stores the tuned behaviour once its run is in), so behaviour_id is 0 and the gateway
// tags its windows with the run's params.
void ToProto(const RunJob& job, v1::RunJob* out);

}  // namespace comot::server
