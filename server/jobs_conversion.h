// proto/comot/v1/jobs.proto (and GrowLibraryRequest, which starts a job) ↔ the core's JobRunner types.
#pragma once

#include <optional>
#include <string>

#include "comot/v1/jobs.pb.h"
#include "comot/v1/library.pb.h"
#include "engine/common/status.h"
#include "server/core/job_runner.h"
#include "storage/records.h"

namespace comot::server {

// INTERNAL when the stored result is not the document JobRunner writes.
Status ToProto(const JobRecord& job, v1::Job* out);

// The store's state name of a Job.State ("running", …); INVALID_ARGUMENT naming `field` for
// STATE_UNSPECIFIED or a number this server does not know.
Result<std::string> JobStateFromProto(int state, std::string_view field);

// Zeros take the contract's defaults (max_steps 50, tune_budget 10, run_seconds 60); the core
// checks the ranges.
Result<GrowthRequest> GrowthRequestFromProto(const v1::GrowLibraryRequest& request);

}  // namespace comot::server
