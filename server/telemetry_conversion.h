// proto/comot/v1/telemetry.proto ↔ the core's TelemetryIngestor types.
#pragma once

#include "comot/v1/telemetry.pb.h"
#include "engine/common/status.h"
#include "server/core/telemetry_ingestor.h"

namespace comot::server {

// INVALID_ARGUMENT for what only the wire can get wrong: a sequence beyond int64, params with a
// parameter left out, an unknown label. The window's content is the core's to judge.
Result<TelemetryWindowInput> WindowFromProto(const v1::TelemetryWindow& window);

void ToProto(const WindowReceipt& receipt, v1::WindowAck* out);

// The acknowledgement of a window refused before it reached the core (WindowFromProto failed).
void RejectedAck(const v1::TelemetryWindow& window, const Status& why, v1::WindowAck* out);

}  // namespace comot::server
