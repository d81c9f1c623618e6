// proto/comot/v1/gateway.proto ↔ the core's GatewayHub types.
#pragma once

#include "comot/v1/gateway.pb.h"
#include "server/core/gateway_hub.h"

namespace comot::server {

// register.software is written to the log, so it must be one line of printable text (no control
// character: a newline would forge log lines) of at most kMaxSoftwareBytes; INVALID_ARGUMENT else.
inline constexpr size_t kMaxSoftwareBytes = 200;
Result<GatewayRegistration> RegistrationFromProto(const v1::Register& registration);

// The hub's runs start from a fresh placement, in ten-tick windows, of a stored behaviour the gateway
// tags its windows with.
// A sequence beyond 2^63 - 1 (never stored) reads as 0, so such a result names no stored window.
GatewayRunResult RunResultFromProto(const v1::RunResult& result);

void ToProto(const RunJob& job, v1::RunJob* out);
void ToProto(const RunCancellation& cancellation, v1::CancelRun* out);

}  // namespace comot::server
