// GatewayRuntime: a robot swarm as a gateway of comotd (proto/comot/v1/gateway.proto). It connects
// with the bearer token (and TLS when configured), registers the swarm's platform, runs each RunJob
// the server sends on the swarm (run_executor.h) and streams the windows, tagged with the run's
// behaviour, then the RunResult.
//
// Nothing the robots produced is lost: every window goes into the WindowSpool before it is sent and
// leaves it only when the server acknowledges it. When the stream drops or the server restarts the
// runtime reconnects with exponential backoff and jitter, learns from Registered which sequence the
// server holds, and resends the rest in sequence order before anything new — so the server's "last
// acknowledged sequence" never skips a window still in flight. A full spool blocks the run (flow
// control): a slow or absent server slows the robots' producer instead of growing memory.
//
// A run belongs to its connection, as on the server (server/core/gateway_hub.h): when the connection
// drops the server fails the run, so the runtime stops it and forgets queued ones; their windows stay
// spooled. Refusals that no retry can fix — unknown platform, robot count, bad token — end Serve with
// the server's status.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <optional>
#include <string>

#include "comot/v1/gateway.grpc.pb.h"
#include "contract/client_channel.h"
#include "engine/platform/swarm_platform.h"
#include "robot_gateways/gateway/run_executor.h"
#include "robot_gateways/gateway/window_spool.h"

namespace comot::gateway {

struct GatewayOptions {
  std::string gateway_id;                   // stable across restarts: the server resumes by it
  std::string software = "comot-gateway/0.1";
  RunPacing pacing;
  std::chrono::milliseconds first_backoff{100};
  std::chrono::milliseconds max_backoff{1000};  // reconnects within about a second of the server's return
  std::uint64_t jitter_seed = 1;
};

// What a gateway did, for its final log line and for tests.
struct GatewaySummary {
  int connections = 0;  // successful registrations
  int runs_completed = 0, runs_cancelled = 0, runs_failed = 0;
  std::uint64_t windows_produced = 0;
  std::uint64_t windows_sent = 0;  // including resends
  std::uint64_t acks_accepted = 0, acks_duplicate = 0, acks_rejected = 0;
  std::size_t spooled_at_exit = 0;
};

class GatewayRuntime {
 public:
  // `swarm` and `spool` must outlive the runtime; only the runtime's run thread drives the swarm.
  GatewayRuntime(SwarmPlatform& swarm, contract::ClientChannel channel, WindowSpool& spool, GatewayOptions options);
  ~GatewayRuntime();  // Stop()

  // Serves until Stop(). The summary, or the server's refusal of the registration (NOT_FOUND,
  // INVALID_ARGUMENT, UNAUTHENTICATED, PERMISSION_DENIED) as the status to exit with.
  grpc::Status Serve(GatewaySummary* summary);

  // What the gateway has done so far (spooled_at_exit stays 0 until Serve returns).
  GatewaySummary Progress();

  // From any thread: ends Serve — the run in progress is cancelled and reported, the windows sent
  // get up to 2 s for their acknowledgements; whatever is left stays in the spool.
  void Stop();

 private:
  using Stream = grpc::ClientReaderWriter<v1::GatewayMessage, v1::ServerMessage>;

  void RunJobs();
  bool RunShouldStop();  // the run on the robots is cancelled, or the gateway is stopping
  Status KeepWindow(const v1::RunJob& job, std::vector<TrajectoryFrame> frames, std::uint64_t* first,
                    std::uint64_t* last);
  // One connection, from Connect to its end; fills `refusal` when the server refused to register.
  void ServeConnection(std::optional<grpc::Status>* refusal);
  void ReadMessages(Stream& stream);
  bool SendPending(Stream& stream, std::uint64_t* sent_through);
  void ConnectionLost();

  SwarmPlatform& swarm_;
  contract::ClientChannel channel_;
  WindowSpool& spool_;
  const GatewayOptions options_;

  std::mutex mutex_;
  std::condition_variable changed_;
  bool stopping_ = false;
  bool served_ = false;  // Serve has finished
  bool connected_ = false;
  std::deque<v1::RunJob> jobs_;                 // received, not started
  std::optional<std::string> current_run_;      // the run on the robots
  bool cancel_current_ = false;
  std::deque<v1::GatewayMessage> results_;      // RunResults waiting for their windows to be sent
  grpc::ClientContext* live_context_ = nullptr;  // the open stream's, to cancel it on Stop
  GatewaySummary summary_;
};

}  // namespace comot::gateway
