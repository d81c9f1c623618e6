// What the service-core tests share: a core over a real SQLite file in a temporary directory that can
// be restarted like a server, Sphero recordings turned into telemetry windows, and a simulated gateway
// — a thread that takes run jobs from its session, runs them on a SpheroSwarm and completes them. The
// simulation is test-only: the core itself never links a robot gateway.
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "robot_gateways/sphero/sphero_swarm.h"
#include "server/core/service_core.h"
#include "storage/store_test_support.h"

namespace comot {

inline constexpr std::string_view kSphero = "spherobolt";
inline constexpr int kTestTicks = 40;  // 10 s of Sphero time per recording

inline const ServerArtefacts& BundledArtefacts() {
  static const ServerArtefacts artefacts = [] {
    Result<ServerArtefacts> loaded = ServerArtefacts::Load(std::nullopt);
    EXPECT_TRUE(loaded.ok()) << loaded.status().message();
    return std::move(loaded).value();
  }();
  return artefacts;
}

inline Trajectory RecordSphero(const SwarmParams& params, int ticks, std::uint64_t seed) {
  SpheroSwarm swarm;
  swarm.Reset(seed);
  return swarm.Run(params, ticks);
}

class CoreTest : public ::testing::Test {
 protected:
  void SetUp() override { Restart(); }
  void TearDown() override {
    core_.reset();
    store_.reset();
  }

  // Stops the core and closes the store, then opens both again on the same file.
  void Restart(ServiceCoreOptions options = {}) {
    core_.reset();
    store_.reset();
    Result<std::unique_ptr<Store>> store = Store::Open(dir_.path() / "comot.db");
    ASSERT_TRUE(store.ok()) << store.status().message();
    store_ = std::move(*store);
    Result<std::unique_ptr<ServiceCore>> core = ServiceCore::Start(*store_, BundledArtefacts(), options);
    ASSERT_TRUE(core.ok()) << core.status().message();
    core_ = std::move(*core);
  }

  Store& store() { return *store_; }
  ServiceCore& core() { return *core_; }

  BehaviourRecord Behaviour(std::string_view platform, std::string_view name) {
    Result<std::vector<BehaviourRecord>> all = core().platforms().ListBehaviours(platform);
    EXPECT_TRUE(all.ok());
    for (const BehaviourRecord& b : *all) {
      if (b.name == name) return b;
    }
    ADD_FAILURE() << "no behaviour " << name;
    return {};
  }

  // A window of the Sphero behaviour `name`'s recording.
  TelemetryWindowInput PresetWindow(std::string_view name, std::int64_t sequence, std::uint64_t seed = 1) {
    const BehaviourRecord b = Behaviour(kSphero, name);
    TelemetryWindowInput window;
    window.gateway_id = "recorder";
    window.sequence = sequence;
    window.platform = std::string(kSphero);
    window.behaviour_id = b.id;
    window.frames = RecordSphero(b.params, kTestTicks, seed).frames;
    return window;
  }

  // One window of each seeded Sphero preset labelled `label` (both labels when empty).
  void IngestPresetWindows(std::string_view label = "") {
    Result<std::vector<BehaviourRecord>> all = core().platforms().ListBehaviours(kSphero);
    ASSERT_TRUE(all.ok());
    for (const BehaviourRecord& b : *all) {
      if (b.origin != "preset" || (!label.empty() && b.label != label)) continue;
      const std::int64_t sequence = ++sequence_;
      Result<WindowReceipt> receipt = core().telemetry().IngestWindow(
          PresetWindow(b.name, sequence, static_cast<std::uint64_t>(sequence)));
      ASSERT_TRUE(receipt.ok()) << receipt.status().message();
    }
  }

  TestTempDir dir_;
  std::unique_ptr<Store> store_;
  std::unique_ptr<ServiceCore> core_;
  std::int64_t sequence_ = 0;
};

// The next command for `session` when it is a run job; a cancellation here fails the test.
inline std::optional<RunJob> NextRunJob(GatewaySession& session, std::chrono::milliseconds timeout) {
  std::optional<GatewayCommand> command = session.NextCommand(timeout);
  if (!command) return std::nullopt;
  if (const RunJob* job = std::get_if<RunJob>(&*command)) return *job;
  ADD_FAILURE() << "expected a run job, got a cancellation of " << std::get<RunCancellation>(*command).run_id;
  return std::nullopt;
}

// A Sphero gateway in a thread. `on_run` sees each run job (numbered from 1) before the simulation
// runs it and may intervene — close the session, touch the store, block — returning false to leave
// the run uncompleted. It speaks to its session as the gRPC gateway link does for a comot-gateway
// (server/gateway_service.cc): the run's telemetry, one window tagged with the run's behaviour, goes
// through StoreWindows, then the result through ReportRun.
class SimulatedSpheroGateway {
 public:
  using RunHook = std::function<bool(const RunJob& job, int run, GatewaySession& session)>;

  explicit SimulatedSpheroGateway(ServiceCore& core, RunHook on_run = {}, std::string id = "sphero-sim") {
    Result<std::shared_ptr<GatewaySession>> session =
        core.gateways().Register({id, std::string(kSphero), 3, 200.0, 200.0});
    EXPECT_TRUE(session.ok()) << session.status().message();
    session_ = *session;
    thread_ = std::thread([this, &core, id, on_run = std::move(on_run)] {
      while (!stop_ && !session_->closed()) {
        std::optional<GatewayCommand> command = session_->NextCommand(std::chrono::milliseconds(20));
        if (!command) continue;
        if (std::holds_alternative<RunCancellation>(*command)) {
          ++cancellations_;
          continue;
        }
        const RunJob* job = &std::get<RunJob>(*command);
        const int run = ++runs_;
        if (on_run && !on_run(*job, run, *session_)) continue;
        TelemetryWindowInput window;
        window.gateway_id = id;
        window.sequence = run;
        window.platform = std::string(kSphero);
        if (job->behaviour_id != 0) window.behaviour_id = job->behaviour_id;
        else window.params = job->params;
        window.frames = RecordSphero(job->params, job->ticks, job->seed).frames;
        const std::vector<WindowReceipt> stored = session_->StoreWindows({std::move(window)}, core.telemetry());
        EXPECT_EQ(stored.at(0).outcome, WindowOutcome::kAccepted) << stored.at(0).rejection.message();
        const Status reported = session_->ReportRun({job->run_id, GatewayRunResult::Outcome::kCompleted, "", run, run});
        EXPECT_TRUE(reported.ok()) << reported.message();
      }
    });
  }
  SimulatedSpheroGateway(const SimulatedSpheroGateway&) = delete;
  SimulatedSpheroGateway& operator=(const SimulatedSpheroGateway&) = delete;
  ~SimulatedSpheroGateway() {
    stop_ = true;
    thread_.join();
    session_->Close();
  }

  int runs() const { return runs_; }
  int cancellations() const { return cancellations_; }
  GatewaySession& session() { return *session_; }

 private:
  std::shared_ptr<GatewaySession> session_;
  std::atomic<bool> stop_{false};
  std::atomic<int> runs_{0};
  std::atomic<int> cancellations_{0};
  std::thread thread_;
};

}  // namespace comot
