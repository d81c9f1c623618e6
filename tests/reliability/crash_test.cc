// comotd killed with SIGKILL at random moments of a busy lab's work — a growth job served by a real
// comot-gateway process (the simulated Sphero swarm), Upload streams from several senders, and
// RebuildLibrary calls, all at once — and started again on the same database and address each time.
// After every restart: the file is intact (PRAGMA integrity_check), every window the server ever
// acknowledged (Upload summaries, GetSender; the gateway's Connect acks through its spool) is stored
// exactly once with no gap below it, the platform's active library version is there and readable,
// and the growth job the kill interrupted says INTERRUPTED — not FAILED, not CANCELLED.
//
// The kill moments are drawn from a seeded RNG (the seed is printed; COMOT_RELIABILITY_SEED sets it).
// ctest's short form kills 3 times; COMOT_RELIABILITY_KILLS=50 is `make reliability`'s long form.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <regex>
#include <thread>

#include "engine/common/rng.h"
#include "server/child_process.h"
#include "server/loopback_port.h"
#include "storage/store.h"
#include "tests/reliability/harness/comot_api.h"
#include "tests/reliability/harness/comotd_child.h"
#include "tests/reliability/harness/scratch_directory.h"
#include "tests/reliability/harness/sphero_windows.h"
#include "tests/reliability/harness/stored_database.h"
#include "tests/reliability/harness/telemetry_streams.h"

namespace comot::reliability {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr std::string_view kToken = "crash-test-token";
constexpr char kGatewayId[] = "crash-gateway";
constexpr int kUploaders = 4;

std::uint64_t FromEnvironment(const char* name, std::uint64_t otherwise) {
  const char* value = std::getenv(name);
  return value != nullptr && *value != '\0' ? std::stoull(value) : otherwise;
}

// A sender that uploads in short streams, each continuing where the server says it stands, as a
// laptop without a spool of its own would; what the server acknowledged to it is kept for the checks.
class Uploader {
 public:
  Uploader(std::string gateway_id, const std::string& address, const WindowTemplates& windows, Rng rng)
      : gateway_id_(std::move(gateway_id)),
        api_(address, std::string(kToken)),
        endpoint_{OwnChannel(address), std::string(kToken), &windows},
        rng_(rng),
        thread_([this] { Run(); }) {}
  ~Uploader() { Stop(); }

  // Once its current stream has ended.
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

  const std::string& gateway_id() const { return gateway_id_; }
  std::uint64_t highest_acknowledged() const { return highest_acknowledged_; }
  std::uint64_t streams_completed() const { return completed_; }

 private:
  void NoteAcknowledged(std::uint64_t sequence) {
    for (std::uint64_t seen = highest_acknowledged_; sequence > seen;) {
      if (highest_acknowledged_.compare_exchange_weak(seen, sequence)) break;
    }
  }

  void Run() {
    while (!stop_) {
      const Result<std::uint64_t> last = api_.LastSequence(gateway_id_);
      if (!last.ok()) {  // comotd is down: retry soon, as a sender would
        std::this_thread::sleep_for(100ms);
        continue;
      }
      NoteAcknowledged(*last);
      const StreamPace pace{20.0, std::chrono::milliseconds(static_cast<int>(rng_.Uniform(300, 1500))), 0ms};
      const StreamOutcome outcome = RunUploadStream(endpoint_, gateway_id_, *last + 1, pace);
      if (!outcome.status.ok()) continue;
      ++completed_;
      for (std::uint64_t sequence : outcome.acknowledged) NoteAcknowledged(sequence);
    }
  }

  const std::string gateway_id_;
  ComotApi api_;
  const StreamEndpoint endpoint_;
  Rng rng_;
  std::atomic<std::uint64_t> highest_acknowledged_{0};
  std::atomic<std::uint64_t> completed_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// RebuildLibrary (activating each new version) every few hundred milliseconds; refusals while comotd is
// down are expected.
class Rebuilder {
 public:
  Rebuilder(const std::string& address, Rng rng)
      : api_(address, std::string(kToken)), rng_(rng), thread_([this] {
          while (!stop_) {
            if (api_.Rebuild(kSphero).ok()) ++rebuilt_;
            std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(rng_.Uniform(100, 400))));
          }
        }) {}
  ~Rebuilder() {
    stop_ = true;
    thread_.join();
  }
  std::uint64_t rebuilt() const { return rebuilt_; }

 private:
  ComotApi api_;
  Rng rng_;
  std::atomic<std::uint64_t> rebuilt_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class CrashTest : public ::testing::Test {
 protected:
  void SetUp() override {
    StartComotd();
    Result<std::vector<v1::Behaviour>> behaviours = api_->Behaviours(kSphero);
    ASSERT_TRUE(behaviours.ok()) << behaviours.status().message();
    presets_ = Presets(*behaviours);
    // Growth starts from the random presets; one collective one lets RebuildLibrary build from the start.
    std::vector<v1::Behaviour> seeds;
    std::copy_if(presets_.begin(), presets_.end(), std::back_inserter(seeds),
                 [](const v1::Behaviour& b) { return b.label() == v1::LABEL_RANDOM || b.name() == "SC1"; });
    const Result<v1::UploadSummary> uploaded = api_->Upload(OneWindowEach(seeds, "recorder", kLibraryWindowTicks));
    ASSERT_TRUE(uploaded.ok()) << uploaded.status().message();
    ASSERT_EQ(uploaded->accepted(), seeds.size());
    const Result<v1::LibraryVersion> first = api_->Rebuild(kSphero);
    ASSERT_TRUE(first.ok()) << first.status().message();
    gateway_ = std::make_unique<testing::ChildProcess>(
        COMOT_GATEWAY_BINARY, dir_.path(), kGatewayId,
        std::vector<std::string>{"--platform", "spherobolt-sim", "--server", address_, "--gateway-id", kGatewayId,
                                 "--token-file", dir_.token_file().string(), "--speed", "40", "--spool",
                                 (dir_.path() / "gateway.spool").string()});
  }

  void StartComotd() {
    const ComotdLaunch launch{.binary = COMOTD_BINARY,
                              .output_dir = dir_.path(),
                              .db = dir_.db_path(),
                              .token_file = dir_.token_file(),
                              .grpc_listen = address_};
    Result<std::unique_ptr<ComotdChild>> started = ComotdChild::Start(launch);
    ASSERT_TRUE(started.ok()) << started.status().message();
    comotd_ = std::move(*started);
    api_ = std::make_unique<ComotApi>(address_, std::string(kToken));
  }

  // The gateway reconnects by itself after each restart; a growth job needs it registered.
  void WaitForGateway() {
    for (const auto deadline = Clock::now() + 30s; Clock::now() < deadline; std::this_thread::sleep_for(50ms)) {
      const Result<std::vector<v1::ConnectedGateway>> gateways = api_->Gateways(kSphero);
      if (gateways.ok() && !gateways->empty()) return;
    }
    FAIL() << "the gateway did not register within 30 s: " << gateway_->err();
  }

  // A growth job that runs for many seconds: each run is 30 s of Sphero time (0.75 s at 40 ×), two
  // drawn random behaviours first keep the library far from balanced however many rounds came before.
  Result<v1::Job> StartGrowth(std::uint64_t seed) {
    v1::GrowLibraryRequest request;
    request.set_platform(std::string(kSphero));
    request.set_initial_random_behaviours(2);
    request.set_run_seconds(30.0);
    request.set_max_steps(50);
    request.set_tune_budget(2);
    request.set_seed(seed);
    Result<v1::Job> job = api_->Grow(request);
    if (!job.ok()) return job;
    for (const auto deadline = Clock::now() + 10s; Clock::now() < deadline; std::this_thread::sleep_for(20ms)) {
      job = api_->GetJob(job->id());
      if (!job.ok() || job->state() != v1::Job::QUEUED) return job;
    }
    return Status::Internal("growth job " + job->id() + " still queued after 10 s");
  }

  // The highest sequence of the gateway the server says it holds.
  std::uint64_t GatewayAcknowledged() {
    const Result<std::uint64_t> last = api_->LastSequence(kGatewayId);
    EXPECT_TRUE(last.ok()) << last.status().message();
    return last.ok() ? *last : 0;
  }

  // What the server told each sender so far: the highest sequence it acknowledged, or said it holds.
  static std::map<std::string, std::uint64_t> Acknowledged(const std::vector<std::unique_ptr<Uploader>>& uploaders,
                                                           std::uint64_t gateway) {
    std::map<std::string, std::uint64_t> acknowledged{{kGatewayId, gateway}};
    for (const auto& uploader : uploaders) acknowledged[uploader->gateway_id()] = uploader->highest_acknowledged();
    return acknowledged;
  }

  // The database as the restarted (or stopped) comotd holds it.
  void ExpectEverythingKept(const std::map<std::string, std::uint64_t>& acknowledged) {
    Result<std::map<std::string, std::vector<std::int64_t>>> stored = IntactSequences(dir_.db_path());
    ASSERT_TRUE(stored.ok()) << stored.status().message();
    for (auto& [sender, sequences] : *stored) {
      const auto it = acknowledged.find(sender);
      const std::vector<std::uint64_t> highest =
          it == acknowledged.end() ? std::vector<std::uint64_t>{} : std::vector<std::uint64_t>{it->second};
      EXPECT_EQ(CheckSender(sender, sequences, highest), "");
    }
    for (const auto& [sender, highest] : acknowledged) {
      if (highest > 0) {
        EXPECT_TRUE(stored->count(sender)) << sender << " acknowledged up to " << highest;
      }
    }
  }

  void ExpectActiveLibraryReadable() {
    const Result<v1::Platform> platform = api_->GetPlatform(kSphero);
    ASSERT_TRUE(platform.ok()) << platform.status().message();
    ASSERT_TRUE(platform->has_active_library_version());
    const Result<v1::LibraryVersion> active = api_->ActiveLibrary(kSphero);
    ASSERT_TRUE(active.ok()) << active.status().message();
    EXPECT_EQ(active->version(), platform->active_library_version());
    EXPECT_TRUE(active->active());
    EXPECT_FALSE(active->library_json().empty());
  }

  ScratchDirectory dir_{"crash_test", kToken};
  const std::string address_ = "127.0.0.1:" + std::to_string(::comot::testing::FreeLoopbackPort());
  std::vector<v1::Behaviour> presets_;
  std::unique_ptr<ComotdChild> comotd_;
  std::unique_ptr<ComotApi> api_;
  std::unique_ptr<testing::ChildProcess> gateway_;
};

TEST_F(CrashTest, KilledAtRandomMomentsItLosesNoAcknowledgedWindowAndMarksTheJobInterrupted) {
  const std::uint64_t seed = FromEnvironment("COMOT_RELIABILITY_SEED", 16);
  const std::uint64_t kills = FromEnvironment("COMOT_RELIABILITY_KILLS", 3);
  std::printf("crash test: %llu kills, seed %llu (COMOT_RELIABILITY_SEED)\n", static_cast<unsigned long long>(kills),
              static_cast<unsigned long long>(seed));
  Rng moments = Rng::Derive(seed, 0);
  const WindowTemplates windows(presets_);
  std::vector<std::unique_ptr<Uploader>> uploaders;
  for (int i = 0; i < kUploaders; ++i) {
    uploaders.push_back(std::make_unique<Uploader>("crash-uploader-" + std::to_string(i), address_, windows,
                                                   Rng::Derive(seed, 100 + static_cast<std::uint64_t>(i))));
  }
  auto rebuilder = std::make_unique<Rebuilder>(address_, Rng::Derive(seed, 200));

  for (std::uint64_t kill = 1; kill <= kills && !HasFailure(); ++kill) {
    ASSERT_NO_FATAL_FAILURE(WaitForGateway());
    const Result<v1::Job> job = StartGrowth(seed + kill);
    ASSERT_TRUE(job.ok()) << job.status().message();
    ASSERT_EQ(job->state(), v1::Job::RUNNING) << job->message();
    const auto delay = std::chrono::milliseconds(static_cast<int>(moments.Uniform(200, 3000)));
    std::this_thread::sleep_for(delay);
    const Result<v1::Job> before = api_->GetJob(job->id());
    ASSERT_TRUE(before.ok()) << before.status().message();
    ASSERT_EQ(before->state(), v1::Job::RUNNING) << "the job ended before the kill: " << before->message();
    const std::uint64_t gateway_acknowledged = GatewayAcknowledged();
    comotd_->Kill();
    // Taken once comotd is gone, so that no acknowledgement arrives after it.
    const std::map<std::string, std::uint64_t> acknowledged = Acknowledged(uploaders, gateway_acknowledged);
    std::printf("kill %llu: %lld ms into job %s (%s); acknowledged so far:", static_cast<unsigned long long>(kill),
                static_cast<long long>(delay.count()), job->id().c_str(), before->message().c_str());
    for (const auto& [sender, highest] : acknowledged) {
      std::printf(" %s %llu", sender.c_str(), static_cast<unsigned long long>(highest));
    }
    std::printf("; %llu rebuilds\n", static_cast<unsigned long long>(rebuilder->rebuilt()));
    std::fflush(stdout);

    ASSERT_NO_FATAL_FAILURE(StartComotd());
    const Result<v1::Job> after = api_->GetJob(job->id());
    ASSERT_TRUE(after.ok()) << after.status().message();
    EXPECT_EQ(after->state(), v1::Job::INTERRUPTED) << v1::Job::State_Name(after->state()) << ": " << after->message();
    EXPECT_EQ(after->message(), kInterruptedJobMessage);
    ExpectActiveLibraryReadable();
    ExpectEverythingKept(acknowledged);
  }

  // The clients stop; the gateway, stopped cleanly, hands over what its spool still holds.
  rebuilder.reset();
  for (const auto& uploader : uploaders) {
    uploader->Stop();
    EXPECT_GT(uploader->streams_completed(), 0u) << uploader->gateway_id();
  }
  ASSERT_NO_FATAL_FAILURE(WaitForGateway());  // a gateway stopped while away keeps its spool
  gateway_->Signal(SIGTERM);
  ASSERT_TRUE(gateway_->HasExited(20s));
  EXPECT_EQ(gateway_->exit_code(), 0) << gateway_->err();
  EXPECT_TRUE(gateway_->WaitForOutput(std::regex("0 left in the spool"), 0ms)) << gateway_->err();
  const std::map<std::string, std::uint64_t> acknowledged = Acknowledged(uploaders, GatewayAcknowledged());
  EXPECT_EQ(comotd_->Stop(20s).value_or(-1), 0) << comotd_->log();
  ExpectEverythingKept(acknowledged);
}

}  // namespace
}  // namespace comot::reliability
