// comot-gateway and comotd as a lab runs them — processes on loopback, a real SQLite file — and
// killed as a lab loses them. Growth jobs' runs go to gateways driving the simulated Sphero swarm and
// the Bullet Pioneer swarm; a gateway killed with SIGKILL while the server had not acknowledged its last windows, and
// a server killed with SIGKILL in the middle of a run, both end with every window of the gateway
// stored exactly once: sequences 1…N, none twice, none missing.
#include <csignal>
#include <iterator>
#include <regex>
#include <sstream>
#include <set>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#ifdef COMOT_FAKE_BLUEZ_BINARY
#include "robot_gateways/sphero/ble/private_bus.h"
#endif
#include "server/child_process.h"
#include "server/comotd_test_support.h"
#include "server/loopback_port.h"
#include "storage/store.h"

namespace comot::server::testing {
namespace {

using ::comot::testing::ChildProcess;
using ::testing::HasSubstr;
using namespace std::chrono_literals;

constexpr char kGatewayId[] = "sphero-lab";

// The fixture's helpers (uploads, behaviours) talk to comotd the process, not an in-process server.
class GatewayProcessTest : public ComotdTest {
 protected:
  void SetUp() override {
    token_file_ = dir_.path() / "token";
    std::ofstream(token_file_) << kToken << "\n";
    std::filesystem::permissions(token_file_, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
    std::filesystem::create_directories(dir_.path() / "var");
    address_ = "127.0.0.1:" + std::to_string(::comot::testing::FreeLoopbackPort());
    StartComotd();
    ASSERT_EQ(UploadPresetWindows(v1::LABEL_RANDOM).accepted(), 6u);  // where growth starts
  }

  void StartComotd() {
    comotd_ = std::make_unique<ChildProcess>(
        COMOTD_BINARY, dir_.path(), "comotd",
        std::vector<std::string>{"--grpc-listen", address_, "--http-listen", "127.0.0.1:0", "--db", Options().db_path,
                                 "--token-file", token_file_.string()});
    ASSERT_TRUE(comotd_->WaitForOutput(std::regex("gRPC " + address_), 10s)) << comotd_->err();
    channel_ = grpc::CreateChannel(address_, grpc::InsecureChannelCredentials());
    library_ = v1::LibraryService::NewStub(channel_);
    telemetry_ = v1::TelemetryService::NewStub(channel_);
    jobs_ = v1::JobService::NewStub(channel_);
  }

  // The gateway as a lab starts it: the simulated swarm 40 × real time, its spool in the test's
  // directory (the simulated Sphero unless another platform is named).
  std::unique_ptr<ChildProcess> StartGateway(const std::string& platform = "spherobolt-sim",
                                             const std::string& gateway_id = kGatewayId) {
    auto gateway = std::make_unique<ChildProcess>(
        COMOT_GATEWAY_BINARY, dir_.path(), gateway_id,
        std::vector<std::string>{"--platform", platform, "--server", address_, "--gateway-id", gateway_id,
                                 "--token-file", token_file_.string(), "--speed", "40", "--spool",
                                 (dir_.path() / (gateway_id + ".spool")).string()});
    EXPECT_TRUE(gateway->WaitForOutput(std::regex("registered "), 10s)) << gateway->err();
    return gateway;
  }

  v1::Job Grow(double run_seconds, std::uint32_t max_steps, std::string_view platform = kSphero,
               std::uint32_t initial_random_behaviours = 0, std::uint32_t tune_budget = 2) {
    v1::GrowLibraryRequest request;
    request.set_platform(std::string(platform));
    request.set_initial_random_behaviours(initial_random_behaviours);
    request.set_run_seconds(run_seconds);
    request.set_max_steps(max_steps);
    request.set_tune_budget(tune_budget);
    request.set_seed(5);
    v1::Job job;
    const grpc::Status status = library_->GrowLibrary(Context().get(), request, &job);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return job;
  }

  v1::Job WaitForJob(const std::string& id, std::chrono::seconds timeout) {
    v1::Job job;
    for (auto deadline = std::chrono::steady_clock::now() + timeout; std::chrono::steady_clock::now() < deadline;) {
      v1::GetJobRequest request;
      request.set_job_id(id);
      EXPECT_TRUE(jobs_->GetJob(Context().get(), request, &job).ok());
      if (job.state() != v1::Job::QUEUED && job.state() != v1::Job::RUNNING) return job;
      std::this_thread::sleep_for(50ms);
    }
    ADD_FAILURE() << "job " << id << " still " << v1::Job::State_Name(job.state());
    return job;
  }

  // Windows the gateway's runs have filed under tuned behaviours so far.
  std::uint64_t TunedWindows() {
    std::uint64_t windows = 0;
    for (const v1::Behaviour& b : Behaviours()) {
      if (b.origin() == v1::BEHAVIOUR_ORIGIN_TUNED) windows += b.window_count();
    }
    return windows;
  }

  void WaitForTunedWindows(std::uint64_t at_least) {
    for (auto deadline = std::chrono::steady_clock::now() + 30s;
         TunedWindows() < at_least && std::chrono::steady_clock::now() < deadline;) {
      std::this_thread::sleep_for(20ms);
    }
    ASSERT_GE(TunedWindows(), at_least);
  }

  static void Stop(ChildProcess& process) {
    process.Signal(SIGTERM);
    ASSERT_TRUE(process.HasExited(10s));
    EXPECT_EQ(process.exit_code(), 0) << process.err();
  }

  // A clean stop leaves the gateway's spool empty; then comotd stops and the database holds every
  // window of the gateway once.
  void StopAndExpectNothingLost(ChildProcess& gateway) {
    Stop(gateway);
    EXPECT_THAT(gateway.err(), HasSubstr("0 left in the spool"));
    StopComotd();
    ExpectEveryWindowStoredOnce(kSphero, kGatewayId);
  }

  void StopComotd() {
    channel_.reset();
    library_.reset();
    telemetry_.reset();
    jobs_.reset();
    Stop(*comotd_);
  }

  // Reads a gateway's windows from the database of the stopped comotd: every sequence 1…N once.
  void ExpectEveryWindowStoredOnce(std::string_view platform, const std::string& gateway_id) {
    Result<std::unique_ptr<Store>> store = Store::Open(Options().db_path);
    ASSERT_TRUE(store.ok()) << store.status().message();
    auto windows = (*store)->ListWindows(platform);
    ASSERT_TRUE(windows.ok()) << windows.status().message();
    std::vector<std::int64_t> sequences;
    for (const auto& w : *windows) {
      if (w.gateway_id == gateway_id) sequences.push_back(w.sequence);
    }
    ASSERT_FALSE(sequences.empty()) << gateway_id;
    const std::set<std::int64_t> unique(sequences.begin(), sequences.end());
    EXPECT_EQ(unique.size(), sequences.size()) << "a window of " << gateway_id << " stored twice";
    EXPECT_EQ(*unique.begin(), 1);
    EXPECT_EQ(*unique.rbegin(), static_cast<std::int64_t>(unique.size())) << "a window of " << gateway_id << " missing";
  }

  std::string address_;
  std::unique_ptr<ChildProcess> comotd_;
};

TEST_F(GatewayProcessTest, AGrowthJobRunsOnTheGatewayProcess) {
  auto gateway = StartGateway();
  const v1::Job done = WaitForJob(Grow(15.0, 2).id(), 60s);
  EXPECT_EQ(done.state(), v1::Job::SUCCEEDED) << done.message();
  EXPECT_GT(TunedWindows(), 0u);
  StopAndExpectNothingLost(*gateway);
  EXPECT_THAT(gateway->err(), HasSubstr("0 failed"));
  EXPECT_THAT(gateway->err(), HasSubstr("0 rejected;"));
}

// Two gateways at once — the Bullet Pioneer swarm and the simulated Sphero — each serving its
// platform's whole iterative growth job, until the library is balanced (every tuned behaviour judged
// by the ground truth on the gateway's robots); the Pioneer's starts from nothing (configurations
// drawn within its bounds).
TEST_F(GatewayProcessTest, APioneerAndASpheroGatewayServeTheirPlatformsGrowthAtOnce) {
  auto sphero = StartGateway();
  auto pioneer = StartGateway("pioneer3dx", "pioneer-lab");
  const v1::Job sphero_job = Grow(15.0, 0, kSphero, 0, 10);
  const v1::Job pioneer_job = Grow(15.0, 0, "pioneer3dx", 2, 10);
  for (const v1::Job& done : {WaitForJob(sphero_job.id(), 120s), WaitForJob(pioneer_job.id(), 120s)}) {
    EXPECT_EQ(done.state(), v1::Job::SUCCEEDED) << done.message();
    EXPECT_EQ(done.result().stop(), "balanced") << done.message();
    EXPECT_GE(done.result().counts().collective(), done.result().counts().random()) << done.message();
  }
  Stop(*sphero);
  Stop(*pioneer);
  EXPECT_THAT(pioneer->err(), HasSubstr("registered pioneer3dx (8 robots)"));
  EXPECT_THAT(pioneer->err(), HasSubstr("0 failed"));
  StopComotd();
  ExpectEveryWindowStoredOnce(kSphero, kGatewayId);
  ExpectEveryWindowStoredOnce("pioneer3dx", "pioneer-lab");
}

// The server is frozen (SIGSTOP) so the gateway's last windows go unacknowledged, then the gateway
// is killed. Started again on its spool it resends them; the server stores the ones it lacks.
TEST_F(GatewayProcessTest, AGatewayKilledWithUnacknowledgedWindowsResendsThemFromItsSpool) {
  auto gateway = StartGateway();
  const v1::Job started = Grow(60.0, 3);
  WaitForTunedWindows(4);
  comotd_->Signal(SIGSTOP);
  std::this_thread::sleep_for(500ms);  // ~8 windows at 40 × real time
  gateway->Signal(SIGKILL);
  ASSERT_TRUE(gateway->HasExited(5s));
  comotd_->Signal(SIGCONT);

  gateway = StartGateway();
  const std::optional<std::vector<std::string>> resend =
      gateway->WaitForOutput(std::regex(R"(spool \S+: (\d+) windows to resend)"), 1s);
  ASSERT_TRUE(resend) << gateway->err();
  EXPECT_GT(std::stoi((*resend)[1]), 0);
  const v1::Job ended = WaitForJob(started.id(), 120s);
  if (ended.state() == v1::Job::FAILED) {
    EXPECT_THAT(ended.message(), HasSubstr(kGatewayId));
  } else {
    EXPECT_EQ(ended.state(), v1::Job::SUCCEEDED) << ended.message();
  }
  StopAndExpectNothingLost(*gateway);
}

// SIGTERM while the server does not answer (frozen with SIGSTOP): the gateway waits for the
// acknowledgements for a bounded time, then exits cleanly and keeps the rest in its spool.
TEST_F(GatewayProcessTest, AGatewayStopsWithinSecondsWhenTheServerDoesNotAnswer) {
  auto gateway = StartGateway();
  Grow(60.0, 3);
  WaitForTunedWindows(4);
  comotd_->Signal(SIGSTOP);
  std::this_thread::sleep_for(300ms);
  const auto stopping = std::chrono::steady_clock::now();
  gateway->Signal(SIGTERM);
  const bool exited = gateway->HasExited(10s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - stopping).count();
  comotd_->Signal(SIGCONT);
  ASSERT_TRUE(exited);
  EXPECT_EQ(gateway->exit_code(), 0) << gateway->err();
  EXPECT_LT(seconds, 4.0);
  const std::optional<std::vector<std::string>> left =
      gateway->WaitForOutput(std::regex(R"((\d+) left in the spool)"), 1s);
  ASSERT_TRUE(left) << gateway->err();
  EXPECT_GT(std::stoi((*left)[1]), 0);
}

// kill -9 of comotd mid-run and a restart on the same database and address: the gateway reconnects
// by itself, the interrupted job is marked INTERRUPTED with the reason, and nothing is lost or doubled.
TEST_F(GatewayProcessTest, AServerKilledMidRunLosesNoWindowOfTheGateway) {
  auto gateway = StartGateway();
  const v1::Job started = Grow(60.0, 3);
  WaitForTunedWindows(4);
  comotd_->Signal(SIGKILL);
  ASSERT_TRUE(comotd_->HasExited(5s));
  StartComotd();
  ASSERT_TRUE(gateway->WaitForOutput(std::regex(R"(registered spherobolt[^\n]*\n[\s\S]*registered spherobolt)"), 10s))
      << gateway->err();
  const v1::Job ended = WaitForJob(started.id(), 10s);
  EXPECT_EQ(ended.state(), v1::Job::INTERRUPTED);
  EXPECT_EQ(ended.message(), kInterruptedJobMessage);
  // A new job on the restarted server runs on the reconnected gateway.
  EXPECT_EQ(WaitForJob(Grow(15.0, 1).id(), 60s).state(), v1::Job::SUCCEEDED);
  StopAndExpectNothingLost(*gateway);
}

// The robot-laptop path without a growth job: `comot-gateway record --upload` runs a preset and
// uploads its windows, filed under the preset's behaviour; a second recording without the first's
// spool continues the sequence above what the server holds; a recording while the server is away
// stays in the spool and goes up first with the next one.
TEST_F(GatewayProcessTest, RecordUploadsARunAndNeverReusesASequence) {
  const std::uint64_t sr1_before = Behaviour("SR1").window_count();
  const auto record = [&](std::vector<std::string> extra, const std::string& server,
                          const std::string& preset = "SR1") {
    std::vector<std::string> args{"record", "--platform", "spherobolt-sim", "--gateway-id", "laptop", "--server", server,
                                  "--token-file", token_file_.string(), "--preset", preset, "--seconds", "20",
                                  "--speed", "max"};
    args.insert(args.end(), extra.begin(), extra.end());
    auto process = std::make_unique<ChildProcess>(COMOT_GATEWAY_BINARY, dir_.path(), "record", args);
    EXPECT_TRUE(process->HasExited(30s));
    return process;
  };
  auto first = record({"--upload"}, address_);
  EXPECT_EQ(first->exit_code(), 0) << first->err();
  EXPECT_THAT(first->err(), HasSubstr("windows 1–8"));  // 20 s of 0.25 s ticks, ten ticks a window
  EXPECT_THAT(first->err(), HasSubstr("uploaded: 8 accepted, 0 duplicate, 0 rejected; 0 left in the spool"));
  EXPECT_EQ(Behaviour("SR1").window_count(), sr1_before + 8);

  auto second = record({"--upload", "--seed", "2"}, address_);  // no spool: the server says where to go on
  EXPECT_EQ(second->exit_code(), 0) << second->err();
  EXPECT_THAT(second->err(), HasSubstr("windows 9–16"));

  const std::string spool = (dir_.path() / "laptop.spool").string();
  const std::string nobody = "127.0.0.1:" + std::to_string(::comot::testing::FreeLoopbackPort());
  auto with_spool = record({"--upload", "--spool", spool, "--seed", "3"}, address_);
  EXPECT_EQ(with_spool->exit_code(), 0) << with_spool->err();
  EXPECT_THAT(with_spool->err(), HasSubstr("windows 17–24"));
  auto away = record({"--spool", spool, "--seed", "4"}, nobody);  // recorded only
  EXPECT_EQ(away->exit_code(), 0) << away->err();
  EXPECT_THAT(away->err(), HasSubstr("windows 25–32"));
  EXPECT_THAT(away->err(), HasSubstr("8 windows kept in"));
  auto back = record({"--upload", "--spool", spool, "--seed", "5"}, address_);
  EXPECT_EQ(back->exit_code(), 0) << back->err();
  EXPECT_THAT(back->err(), HasSubstr("windows 33–40"));
  EXPECT_THAT(back->err(), HasSubstr("uploaded: 16 accepted, 0 duplicate, 0 rejected; 0 left in the spool"));
  EXPECT_EQ(Behaviour("SR1").window_count(), sr1_before + 40);
  auto unreachable = record({"--upload", "--spool", spool}, nobody);
  ASSERT_TRUE(unreachable->HasExited(1s));
  EXPECT_EQ(unreachable->exit_code(), 7) << unreachable->err();  // UNAVAILABLE (contract/status_codes.h)

  auto unknown = record({"--upload"}, address_, "XX9");
  EXPECT_EQ(unknown->exit_code(), 2);
  EXPECT_THAT(unknown->err(), HasSubstr("spherobolt has no preset 'XX9' (SC1, SC2, SC3, SC4, SC5, SC6, SR1, SR2, SR3, SR4, SR5, SR6)"));
  auto outside = record({"--upload", "--params", "Vmax=900"}, address_);
  EXPECT_EQ(outside->exit_code(), 2);
  EXPECT_THAT(outside->err(), HasSubstr("Vmax"));
  StopComotd();
  ExpectEveryWindowStoredOnce(kSphero, "laptop");
}

// `comot-gateway tune-live`: the server proposes, the gateway's robots run each proposal and answer
// with their frames, until the server's stop rule or the step budget; the gateway prints the reward
// trace and the robot-space parameters, then judges them on the robots by the ground truth.
TEST_F(GatewayProcessTest, TuneLiveRunsTheServersProposalsOnTheRobots) {
  ASSERT_EQ(UploadPresetWindows(v1::LABEL_COLLECTIVE, "recorder-2").accepted(), 6u);
  Rebuild();
  ChildProcess tune(COMOT_GATEWAY_BINARY, dir_.path(), "tune-live",
                    {"tune-live", "--platform", "spherobolt-sim", "--gateway-id", "laptop", "--server", address_,
                     "--token-file", token_file_.string(), "--preset", "SR1", "--speed", "max", "--max-steps", "4",
                     "--target-reward", "5", "--verify-seconds", "20"});
  ASSERT_TRUE(tune.HasExited(30s));
  EXPECT_EQ(tune.exit_code(), 0) << tune.err();
  EXPECT_THAT(tune.out(), HasSubstr("step 1: running 2.5 s\n"));
  EXPECT_THAT(tune.out(), HasSubstr("step 4: running 2.5 s, previous reward "));
  EXPECT_THAT(tune.out(), HasSubstr("step budget reached after 4 steps with library version 1"));
  const std::optional<std::vector<std::string>> trace =
      tune.WaitForOutput(std::regex(R"(reward trace:((?: -?[0-9.e-]+)+)\n)"), 0ms);
  ASSERT_TRUE(trace) << tune.out();
  std::istringstream rewards((*trace)[1]);
  EXPECT_EQ(std::distance(std::istream_iterator<double>(rewards), std::istream_iterator<double>()), 4);
  EXPECT_THAT(tune.out(), HasSubstr("robot-space parameters (spherobolt): Ws="));
  // Whether it swarms is then measured on the robots, not taken from the library's reward: 20 s of
  // 0.25 s ticks after the 10 s transient are four judged windows.
  EXPECT_TRUE(tune.WaitForOutput(std::regex(R"(ground truth on the robots \(20 s of the tuned configuration\): [0-4] of 4 )"
                                            R"(judged windows collective \(\d+ %; needs 50 %\) — (NOT )?collective)"),
                                 0ms))
      << tune.out();

  ChildProcess refused(COMOT_GATEWAY_BINARY, dir_.path(), "tune-live",
                       {"tune-live", "--platform", "spherobolt-sim", "--gateway-id", "laptop", "--server", address_,
                        "--token-file", token_file_.string(), "--preset", "SR1", "--library-version", "9"});
  ASSERT_TRUE(refused.HasExited(10s));
  EXPECT_EQ(refused.exit_code(), 3) << refused.err();  // NOT_FOUND
  EXPECT_THAT(refused.err(), HasSubstr("live tuning: NOT_FOUND"));
}

#ifdef COMOT_FAKE_BLUEZ_BINARY
// Real BOLTs as a lab's laptop reaches them, with the fake BlueZ in place of the adapter: the
// gateway process discovers the three robots over D-Bus, connects and checks them, runs a preset in
// real time under the lab controller and uploads what they streamed.
class BoltGatewayProcessTest : public GatewayProcessTest {
 protected:
  // The fake BlueZ as a process of its own on a private bus, serving three BOLTs.
  void StartBluez(std::vector<std::string> args) {
    Result<std::unique_ptr<sphero::testing::PrivateBus>> bus = sphero::testing::PrivateBus::Start();
    ASSERT_TRUE(bus.ok()) << bus.status().message();
    bus_ = std::move(bus).value();
    args.insert(args.begin(), {"--bus", bus_->address(), "--robots", "3"});
    bluez_ = std::make_unique<ChildProcess>(COMOT_FAKE_BLUEZ_BINARY, dir_.path(), "fake-bluez", args);
    ASSERT_TRUE(bluez_->WaitForOutput(std::regex("serving 3 BOLTs"), 10s)) << bluez_->err();
  }

  std::unique_ptr<sphero::testing::PrivateBus> bus_;
  std::unique_ptr<ChildProcess> bluez_;
};

TEST_F(BoltGatewayProcessTest, TheBoltGatewayRecordsRealRobotsThroughBluez) {
  ASSERT_NO_FATAL_FAILURE(StartBluez({"--split", "7"}));
  const std::uint64_t sc1_before = Behaviour("SC1").window_count();
  const auto record = [&](const std::string& speed) {
    return std::make_unique<ChildProcess>(
        COMOT_GATEWAY_BINARY, dir_.path(), "record-bolt",
        std::vector<std::string>{"record", "--platform", "spherobolt", "--bluez-bus", bus_->address(), "--gateway-id",
                                 "bolt-laptop", "--server", address_, "--token-file", token_file_.string(), "--preset",
                                 "SC1", "--seconds", "5", "--speed", speed, "--upload"});
  };
  auto too_fast = record("max");
  ASSERT_TRUE(too_fast->HasExited(10s));
  EXPECT_EQ(too_fast->exit_code(), 2);
  EXPECT_THAT(too_fast->err(), HasSubstr("spherobolt drives real robots, which run only in real time"));

  const auto started = std::chrono::steady_clock::now();
  auto recorded = record("realtime");
  ASSERT_TRUE(recorded->HasExited(40s));
  EXPECT_EQ(recorded->exit_code(), 0) << recorded->err();
  EXPECT_GE(std::chrono::steady_clock::now() - started, 5s);  // the robots' own time
  EXPECT_THAT(recorded->err(), HasSubstr("windows 1–2"));     // 5 s of 0.25 s ticks, ten a window
  EXPECT_THAT(recorded->err(), HasSubstr("uploaded: 2 accepted, 0 duplicate, 0 rejected"));
  EXPECT_EQ(Behaviour("SC1").window_count(), sc1_before + 2);
}

// A growth job served by a gateway on real BOLTs — here one robot on each of three adapters, as a
// lab spreads them when one adapter's links are unreliable: the server's runs go to the robots in
// real time, their telemetry comes back, and every window is stored once.
TEST_F(BoltGatewayProcessTest, AGrowthJobRunsOnRealBoltsSpreadOverThreeAdapters) {
  ASSERT_NO_FATAL_FAILURE(StartBluez({"--adapters", "3"}));
  ChildProcess gateway(COMOT_GATEWAY_BINARY, dir_.path(), "bolt-lab",
                       {"--platform", "spherobolt", "--bluez-bus", bus_->address(), "--links-per-adapter", "1",
                        "--server", address_, "--gateway-id", kGatewayId, "--token-file", token_file_.string(),
                        "--spool", (dir_.path() / "bolt-lab.spool").string()});
  ASSERT_TRUE(gateway.WaitForOutput(std::regex("registered "), 20s)) << gateway.err();
  EXPECT_THAT(gateway.err(), HasSubstr("spherobolt: connected SB-0001 (C8:1D:4F:2A:11:01) via hci0, "
                                       "SB-0002 (C8:1D:4F:2A:11:02) via hci1, SB-0003 (C8:1D:4F:2A:11:03) via hci2"));
  const auto started = std::chrono::steady_clock::now();
  const v1::Job done = WaitForJob(Grow(12.5, 1).id(), 90s);
  EXPECT_EQ(done.state(), v1::Job::SUCCEEDED) << done.message() << gateway.err();
  EXPECT_GE(std::chrono::steady_clock::now() - started, 12.5s);  // a run in the robots' own time
  EXPECT_GT(TunedWindows(), 0u);
  StopAndExpectNothingLost(gateway);
  EXPECT_THAT(gateway.err(), HasSubstr("0 failed"));
}
#endif

}  // namespace
}  // namespace comot::server::testing
