// proto/comot/v1/tuning.proto ↔ the core's LibraryTuner types and LiveTuning's.
#pragma once

#include "comot/v1/tuning.pb.h"
#include "engine/common/status.h"
#include "server/core/library_tuner.h"
#include "server/live_tuning.h"

namespace comot::server {

// Absent budget, seed and tuner take the contract's defaults (kDefaultTuneBudget steps, a fixed seed,
// CoMoT); their ranges and the tuner's name are the core's to check.
Result<TuneRequest> TuneRequestFromProto(const v1::TuneRequest& request);
void ToProto(const TuneOutcome& outcome, v1::TuneResponse* out);

Result<LiveTuningStart> LiveStartFromProto(const v1::TuneLiveStart& start);
void ToProto(const LiveProposal& proposal, v1::TuneLiveProposal* out);
void ToProto(const LiveSession& session, v1::TuneLiveResult* out);

}  // namespace comot::server
