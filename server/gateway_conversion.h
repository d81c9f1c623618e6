// proto/comot/v1/gateway.proto ↔ the core's GatewayHub types.
#pragma once

#include "comot/v1/gateway.pb.h"
#include "server/core/gateway_hub.h"

namespace comot::server {

GatewayRegistration RegistrationFromProto(const v1::Register& registration);

// The hub's runs start from a fresh placement, in ten-tick windows, of a stored behaviour the gateway
// tags its windows with.
void ToProto(const RunJob& job, v1::RunJob* out);
void ToProto(const RunCancellation& cancellation, v1::CancelRun* out);

}  // namespace comot::server
