// What comotd does with one telemetry window from a client up to the point where it would store it,
// as one call for the fuzz targets of both front ends: the wire form's conversion (WindowFromProto),
// the platform's description, every check of the core (ValidateWindowInput) and the encoding of the
// frames into the stored blob (EncodeTrajectoryFrames) — TelemetryApi::UploadWindow's steps through
// TelemetryIngestor's Prepare, which keeps them private, so they are repeated here in its order.
// The platforms are the bundled ones (data/platforms.json), those a fresh server has.
//
// Aborts (fuzz_check.h) when a property the server relies on breaks: a window the checks accept must
// encode, and its blob must decode to its frames as float32.
#pragma once

#include "comot/v1/telemetry.pb.h"
#include "engine/common/status.h"

namespace comot::fuzz {

// Returns what UploadWindow would answer and fills `ack` as an Upload stream acknowledges the window:
// accepted (as a new window, behaviour_id as sent) or rejected with the reason.
Status AcknowledgeAsServer(const v1::TelemetryWindow& window, v1::WindowAck* ack);

}  // namespace comot::fuzz
