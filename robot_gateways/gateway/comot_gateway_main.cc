// comot-gateway: one robot swarm as a gateway of comotd. It registers the swarm's platform, runs
// what the server asks (growth jobs' runs) on the robots, streams their telemetry and resends
// anything unacknowledged after a dropped connection or a restart, from its spool file.
//
//   comot-gateway --platform pioneer3dx --server HOST:PORT --gateway-id lab-pioneers
//                 --token-file token [--tls-ca ca.pem] [--speed realtime|max|N] [--spool FILE]
//
// Exit status: 0 after SIGINT/SIGTERM, 2 for bad flags, and the contract's per-class status when
// the server refuses the registration (contract/status_codes.h: 3 unknown platform, 4 robot count,
// 5 token), 1 for anything else.
#include <atomic>
#include <csignal>
#include <cmath>
#include <iostream>
#include <thread>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "contract/client_channel.h"
#include "contract/status_codes.h"
#include "robot_gateways/gateway/gateway_runtime.h"
#include "robot_gateways/gateway/window_spool.h"
#include "robot_gateways/platform_registry.h"

namespace comot::gateway {
namespace {

struct Flags {
  std::string platform;
  std::string gateway_id;
  contract::ChannelOptions channel;
  std::string speed = "realtime";
  std::string spool;
  std::size_t max_spooled = 4096;
  std::string log_level = "info";
};

// "realtime" 1, "max" 0 (as fast as the swarm computes), or a positive factor.
Result<double> ParseSpeed(const std::string& text) {
  if (text == "realtime") return 1.0;
  if (text == "max") return 0.0;
  try {
    size_t used = 0;
    const double factor = std::stod(text, &used);
    if (used == text.size() && factor > 0 && std::isfinite(factor)) return factor;
  } catch (const std::exception&) {
  }
  return Status::InvalidArgument("--speed '" + text + "' is not realtime, max or a positive factor");
}

// SIGINT and SIGTERM end the gateway cleanly: blocked in every thread, taken by one waiting thread.
sigset_t BlockStopSignals() {
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  return signals;
}

int Run(const Flags& f, const sigset_t& stop_signals) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("comot-gateway"));
  spdlog::set_level(spdlog::level::from_str(f.log_level));
  Result<const RegisteredPlatform*> platform = FindPlatform(f.platform);
  if (!platform.ok()) {
    std::cerr << "comot-gateway: --platform: " << platform.status().message() << "\n";
    return contract::exit_code::kBadFlags;
  }
  Result<double> speed = ParseSpeed(f.speed);
  if (!speed.ok()) {
    std::cerr << "comot-gateway: " << speed.status().message() << "\n";
    return contract::exit_code::kBadFlags;
  }
  if (!(*platform)->simulated && *speed != 1.0) {
    std::cerr << "comot-gateway: " << (*platform)->name << " drives real robots, which run only in real time\n";
    return contract::exit_code::kBadFlags;
  }
  Result<contract::ClientChannel> channel = contract::ClientChannel::Open(f.channel);
  if (!channel.ok()) {
    std::cerr << "comot-gateway: " << channel.status().message() << "\n";
    return contract::exit_code::kBadFlags;
  }
  Result<std::unique_ptr<WindowSpool>> spool = WindowSpool::Open({.path = f.spool, .max_windows = f.max_spooled});
  if (!spool.ok()) {
    std::cerr << "comot-gateway: spool: " << spool.status().message() << "\n";
    return contract::exit_code::kOther;
  }
  for (const SpoolProblem& problem : (*spool)->problems()) {
    spdlog::warn("spool {}: record at byte {}: {}; the other records are kept", f.spool, problem.offset, problem.what);
  }
  if ((*spool)->size() > 0) spdlog::info("spool {}: {} windows to resend", f.spool, (*spool)->size());

  std::unique_ptr<SwarmPlatform> swarm = (*platform)->make();
  GatewayOptions options;
  options.gateway_id = f.gateway_id;
  options.software = "comot-gateway/0.1 " + (*platform)->name;
  options.pacing.speed = *speed;
  GatewayRuntime runtime(*swarm, std::move(*channel), **spool, options);
  // Polls, so it also ends when Serve ends by itself (a refused registration).
  std::atomic<bool> served{false};
  std::thread signal_waiter([&] {
    const timespec poll{.tv_sec = 0, .tv_nsec = 100'000'000};
    while (!served) {
      if (const int signal = sigtimedwait(&stop_signals, nullptr, &poll); signal > 0) {
        spdlog::info("gateway {}: signal {}, stopping", f.gateway_id, signal);
        runtime.Stop();
        return;
      }
    }
  });
  GatewaySummary summary;
  const grpc::Status status = runtime.Serve(&summary);
  served = true;
  signal_waiter.join();
  spdlog::info("gateway {}: {} connection(s); runs {} completed, {} cancelled, {} failed; windows {} produced, {} sent, "
               "acknowledged {} accepted / {} duplicate / {} rejected; {} left in the spool",
               f.gateway_id, summary.connections, summary.runs_completed, summary.runs_cancelled, summary.runs_failed,
               summary.windows_produced, summary.windows_sent, summary.acks_accepted, summary.acks_duplicate,
               summary.acks_rejected, summary.spooled_at_exit);
  if (!status.ok()) {
    std::cerr << "comot-gateway: server refused the registration: " << contract::StatusCodeName(status.error_code())
              << ": " << status.error_message() << "\n";
    return contract::ExitCodeFor(status.error_code());
  }
  return 0;
}

}  // namespace
}  // namespace comot::gateway

int main(int argc, char** argv) {
  using comot::gateway::Flags;
  // Before any thread exists, so every thread inherits the mask and a signal that comes early waits
  // for the waiting thread instead of killing the gateway mid-write.
  const sigset_t stop_signals = comot::gateway::BlockStopSignals();
  Flags f;
  CLI::App app{"comot-gateway: a robot swarm as a gateway of comotd — runs the server's jobs on the robots and "
               "streams their telemetry, losing nothing across reconnects and restarts"};
  std::string platforms;
  for (const comot::RegisteredPlatform& p : comot::RegisteredPlatforms()) platforms += "\n  " + p.name + ": " + p.description;
  app.add_option("--platform", f.platform, "The swarm to drive:" + platforms)->required();
  app.add_option("--gateway-id", f.gateway_id, "Stable id of this gateway (1-128 printable characters)")->required();
  app.add_option("--server", f.channel.address, "comotd's gRPC address HOST:PORT")->envname("COMOT_SERVER")->capture_default_str();
  app.add_option("--token", f.channel.token, "Bearer token (prefer COMOT_TOKEN or --token-file: flags show in `ps`)")
      ->envname("COMOT_TOKEN");
  app.add_option("--token-file", f.channel.token_file, "Read the token from this file (wins over --token)")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-ca", f.channel.tls_ca_file, "Connect with TLS, trusting this PEM CA certificate")
      ->check(CLI::ExistingFile);
  app.add_option("--speed", f.speed, "Robot time per wall time: realtime, max, or a factor N (simulations only)")
      ->capture_default_str();
  app.add_option("--spool", f.spool, "File that keeps unacknowledged windows across gateway restarts (default: memory only)");
  app.add_option("--max-spooled", f.max_spooled, "Unacknowledged windows held before the robots' run waits for the server")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--log-level", f.log_level, "trace, debug, info, warn, error")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : comot::contract::exit_code::kBadFlags;
  }
  return comot::gateway::Run(f, stop_signals);
}
