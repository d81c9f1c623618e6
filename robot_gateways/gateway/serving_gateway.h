// ServingGateway: a GatewayRuntime serving a swarm in a thread of the current process — what a test or
// a bench needs where comot-gateway would be a process. It is the runtime itself, so a test of the
// server meets the gateway a lab runs (same spool, resends, pacing, cancellation, results), not a
// double of it. The spool is in memory unless a path is given.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <utility>

#include "robot_gateways/gateway/gateway_runtime.h"

namespace comot::gateway {

class ServingGateway {
 public:
  struct Options {
    std::string address;  // comotd's gRPC address
    std::string token;
    std::string gateway_id;
    double speed = 0.0;      // robot time per wall time; 0 = as fast as the swarm computes
    std::string spool_path;  // empty: memory only
  };

  // Starts serving at once; a failure to open the channel or the spool is in status().
  ServingGateway(std::unique_ptr<SwarmPlatform> swarm, const Options& options) : swarm_(std::move(swarm)) {
    Result<contract::ClientChannel> channel = contract::ClientChannel::Open({.address = options.address,
                                                                             .token = options.token,
                                                                             .token_file = "",
                                                                             .tls_ca_file = ""});
    Result<std::unique_ptr<WindowSpool>> spool = WindowSpool::Open({.path = options.spool_path});
    if (!channel.ok() || !spool.ok()) {
      const Status& why = channel.ok() ? spool.status() : channel.status();
      status_ = grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, why.message());
      return;
    }
    spool_ = std::move(*spool);
    GatewayOptions gateway;
    gateway.gateway_id = options.gateway_id;
    gateway.software = "comot-gateway/test " + swarm_->description().name;
    gateway.pacing.speed = options.speed;
    runtime_ = std::make_unique<GatewayRuntime>(*swarm_, std::move(*channel), *spool_, gateway);
    thread_ = std::thread([this] {
      status_ = runtime_->Serve(&summary_);
      served_ = true;
    });
  }
  ServingGateway(const ServingGateway&) = delete;
  ServingGateway& operator=(const ServingGateway&) = delete;
  ~ServingGateway() { Stop(); }

  // Stops the runtime and waits for Serve: how it ended (OK, or the server's refusal).
  grpc::Status Stop() {
    if (runtime_) runtime_->Stop();
    if (thread_.joinable()) thread_.join();
    return status_;
  }

  // Waits until `ready` holds for the gateway's progress, up to `timeout`; false at once when Serve
  // has ended (the server refused the registration).
  bool WaitFor(const std::function<bool(const GatewaySummary&)>& ready,
               std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (runtime_ && !served_ && std::chrono::steady_clock::now() < deadline) {
      if (ready(runtime_->Progress())) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  }
  bool WaitUntilRegistered() {
    return WaitFor([](const GatewaySummary& s) { return s.connections > 0; });
  }

  GatewaySummary Progress() { return runtime_ ? runtime_->Progress() : GatewaySummary{}; }
  // The spool's highest sequence: after a registration, at least what the server holds.
  std::uint64_t last_sequence() const { return spool_ ? spool_->last_sequence() : 0; }
  // Valid after Stop().
  const GatewaySummary& summary() const { return summary_; }

 private:
  std::unique_ptr<SwarmPlatform> swarm_;
  std::unique_ptr<WindowSpool> spool_;
  std::unique_ptr<GatewayRuntime> runtime_;
  std::thread thread_;
  std::atomic<bool> served_{false};
  grpc::Status status_;
  GatewaySummary summary_;
};

}  // namespace comot::gateway
