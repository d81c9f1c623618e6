// The two ways telemetry reaches comotd on a long-lived call, as a client that paces its windows
// like a robot produces them: GatewayService.Connect (register, then windows acknowledged one by
// one) and TelemetryService.Upload (windows, then one summary of acknowledgements). Each runs the
// whole call on the calling thread and says what the server acknowledged, so a check can hold the
// store to it.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "comot/v1/gateway.pb.h"
#include "tests/reliability/harness/sphero_windows.h"

namespace comot::reliability {

struct StreamEndpoint {
  std::shared_ptr<grpc::Channel> channel;
  std::string token;
  const WindowTemplates* windows = nullptr;
};

// A window every 1 / windows_per_second, the first `first_after` after the call opened, until
// `duration` from the opening; then the client half-closes.
struct StreamPace {
  double windows_per_second = 2.0;
  std::chrono::milliseconds duration{60'000};
  std::chrono::milliseconds first_after{0};
};

struct StreamOutcome {
  std::string gateway_id;
  // How the call ended: OK is the planned end after the client's half-close.
  grpc::Status status;
  // Windows written: first_sequence, first_sequence + 1, … (sent of them).
  std::uint64_t first_sequence = 1;
  std::uint64_t sent = 0;
  // Sequences the server acknowledged as stored (ACCEPTED or DUPLICATE), in the order it said so.
  std::vector<std::uint64_t> acknowledged;
  // Windows it refused to store (REJECTED), each a failure of the client's windows, not of the server.
  std::uint64_t rejected = 0;
  // From opening the call to its end.
  double seconds = 0;
};

// Upload from `gateway_id`, starting at `first_sequence`.
StreamOutcome RunUploadStream(const StreamEndpoint& endpoint, const std::string& gateway_id,
                              std::uint64_t first_sequence, const StreamPace& pace);

// Connect as `registration` says, then windows from where the server's `registered` answer says it
// stands.
StreamOutcome RunConnectStream(const StreamEndpoint& endpoint, const v1::Register& registration,
                               const StreamPace& pace);

}  // namespace comot::reliability
