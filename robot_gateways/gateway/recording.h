// The robot-laptop path without a growth job (comot-gateway record): run one configuration on the
// robots, keep its windows in the spool, and upload them through TelemetryService.Upload.
//
// The windows carry the configuration's 11 parameters, so the server files them under the
// platform's behaviour with exactly these parameters (a preset's own behaviour for a preset), and
// they go through the same spool as a served gateway's: a recording interrupted by a dead server,
// a crash or Ctrl-C loses nothing, and the next run with the same spool uploads it first. Sequences
// continue above what the server already holds from the gateway id (GetSender), so a laptop without
// its old spool never reuses one.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "comot/v1/types.pb.h"
#include "contract/client_channel.h"
#include "engine/platform/swarm_platform.h"
#include "robot_gateways/gateway/run_executor.h"
#include "robot_gateways/gateway/window_spool.h"

namespace comot::gateway {

struct RecordingOptions {
  std::string gateway_id;
  SwarmParams params;  // robot units, within the platform's bounds
  double seconds = 60.0;
  std::uint64_t seed = 1;  // placement of simulated robots
  std::optional<v1::Label> label;  // labels the behaviour if the server has to create it
  RunPacing pacing;
};

struct Recording {
  RunReport report;  // FAILED naming the parameter, before any robot moved, for a bad configuration
  std::uint64_t first_sequence = 0, last_sequence = 0;  // of its windows; 0 when none
};

// Runs the configuration from a fresh placement and spools its windows of ten ticks; `stop` (polled
// every tick) ends it early, keeping what was recorded.
Recording RecordRun(SwarmPlatform& swarm, WindowSpool& spool, const RecordingOptions& options,
                    const std::function<bool()>& stop);

// Raises the spool's mark to the last sequence the server holds from `gateway_id`. The spool should
// be empty (uploaded) first: the windows it holds up to that mark are forgotten as the server's.
grpc::Status ContinueAboveServer(const contract::ClientChannel& channel, const std::string& gateway_id,
                                 WindowSpool& spool);

struct UploadTotals {
  std::uint64_t accepted = 0, duplicates = 0, rejected = 0;
};

// Uploads every window the spool holds, in sequence order, in streams of at most 256 windows, and
// forgets each one the server answered for — a rejected one too, since sending it again cannot
// change the verdict (`on_rejected` gets its ack for the log). A server that cannot be reached is
// retried with backoff (100 ms doubling to 1 s) for `retry_for`; then, or for any other failure,
// the status is returned and the rest stays spooled.
grpc::Status UploadSpool(const contract::ClientChannel& channel, WindowSpool& spool, std::chrono::milliseconds retry_for,
                         const std::function<void(const v1::WindowAck&)>& on_rejected, UploadTotals* totals);

}  // namespace comot::gateway
