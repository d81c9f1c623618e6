// Library growth end to end: the gateway runtime (robot_gateways/gateway) driving the simulated
// Sphero swarm serves growth jobs that are watched over WatchJob, cancelled, run to balance, and
// stopped by a shutdown.
#include <functional>
#include <memory>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "robot_gateways/gateway/misdescribed_swarm.h"
#include "robot_gateways/gateway/serving_gateway.h"
#include "robot_gateways/sphero/sphero_swarm.h"
#include "server/comotd_test_support.h"

namespace comot::server::testing {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

// A Sphero gateway as a lab runs it — the gateway runtime, streaming each run `speed` × faster than
// real time (0: as fast as the simulation computes) from an in-memory spool.
std::unique_ptr<gateway::ServingGateway> SpheroGateway(const Comotd& server, std::string id, double speed,
                                                       std::unique_ptr<SwarmPlatform> swarm = nullptr) {
  if (!swarm) swarm = std::make_unique<SpheroSwarm>();
  return std::make_unique<gateway::ServingGateway>(
      std::move(swarm), gateway::ServingGateway::Options{.address = server.grpc_address(),
                                                         .token = std::string(kToken),
                                                         .gateway_id = std::move(id),
                                                         .speed = speed,
                                                         .spool_path = ""});
}

// The same swarm registering under a changed description.
std::unique_ptr<SwarmPlatform> Misdescribed(const std::function<void(PlatformDescription&)>& change) {
  return std::make_unique<gateway::MisdescribedSwarm>(std::make_unique<SpheroSwarm>(), change);
}

class GrowthTest : public ComotdTest {
 protected:
  // Six random Sphero behaviours with telemetry: where growth starts.
  void SetUp() override {
    ComotdTest::SetUp();
    ASSERT_EQ(UploadPresetWindows(v1::LABEL_RANDOM).accepted(), 6u);
  }

  v1::Job Grow(double run_seconds, std::uint32_t max_steps = 0) {
    v1::GrowLibraryRequest request;
    request.set_platform(std::string(kSphero));
    request.set_run_seconds(run_seconds);
    request.set_max_steps(max_steps);
    request.set_seed(11);
    v1::Job job;
    const grpc::Status status = library_->GrowLibrary(Context().get(), request, &job);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return job;
  }

  v1::Job GetJob(const std::string& id) {
    v1::GetJobRequest request;
    request.set_job_id(id);
    v1::Job job;
    EXPECT_TRUE(jobs_->GetJob(Context().get(), request, &job).ok());
    return job;
  }

  v1::GetGrowthHistoryResponse History() {
    v1::GetGrowthHistoryRequest request;
    request.set_platform(std::string(kSphero));
    v1::GetGrowthHistoryResponse history;
    EXPECT_TRUE(library_->GetGrowthHistory(Context().get(), request, &history).ok());
    return history;
  }
};

TEST_F(GrowthTest, ConnectChecksTheRegistration) {
  {
    auto context = Context();
    auto stream = gateway_->Connect(context.get());
    v1::GatewayMessage window;
    window.mutable_window()->set_gateway_id("g");
    stream->Write(window);
    stream->WritesDone();
    const grpc::Status status = stream->Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(status.error_message(), HasSubstr("first message of Connect must be register"));
  }
  auto roomba = SpheroGateway(*server_, "roomba-1", 0, Misdescribed([](PlatformDescription& d) { d.name = "roomba"; }));
  EXPECT_FALSE(roomba->WaitUntilRegistered());
  EXPECT_EQ(roomba->Stop().error_code(), grpc::StatusCode::NOT_FOUND);
  auto four = SpheroGateway(*server_, "four", 0, Misdescribed([](PlatformDescription& d) { d.agent_count = 4; }));
  EXPECT_FALSE(four->WaitUntilRegistered());
  const grpc::Status refused = four->Stop();
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(refused.error_message(), HasSubstr("robots: gateway four drives 4 robots"));
}

// The "2-minute growth job": six tuned behaviours of 20 s robot time each. The gateway
// runs each 50× faster than real time, so progress shows within a second and the job is cancelled
// long before it could end.
TEST_F(GrowthTest, AGrowthJobReportsProgressAndCanBeCancelled) {
  auto gateway = SpheroGateway(*server_, "sphero-lab", 50);
  ASSERT_TRUE(gateway->WaitUntilRegistered());
  EXPECT_EQ(gateway->last_sequence(), 0u);

  const v1::Job started = Grow(20.0);
  EXPECT_EQ(started.kind(), v1::Job::GROW_LIBRARY);
  EXPECT_TRUE(started.state() == v1::Job::QUEUED || started.state() == v1::Job::RUNNING);
  {
    v1::GrowLibraryRequest again;
    again.set_platform(std::string(kSphero));
    v1::Job job;
    const grpc::Status status = library_->GrowLibrary(Context().get(), again, &job);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
    EXPECT_THAT(status.error_message(), HasSubstr("already running"));
  }

  v1::WatchJobRequest watch;
  watch.set_job_id(started.id());
  auto context = Context();
  std::unique_ptr<grpc::ClientReader<v1::Job>> updates = jobs_->WatchJob(context.get(), watch);
  std::vector<v1::Job> seen;
  bool cancel_sent = false;
  for (v1::Job job; updates->Read(&job);) {
    seen.push_back(job);
    if (!cancel_sent && job.progress() > 0.0) {
      EXPECT_EQ(job.state(), v1::Job::RUNNING);
      EXPECT_THAT(job.message(), HasSubstr("iteration 1 of 6"));
      // Cancel while the second run is on the gateway (each 20 s run streams eight windows).
      EXPECT_TRUE(gateway->WaitFor([](const gateway::GatewaySummary& s) { return s.acks_accepted > 8; }));
      v1::CancelJobRequest cancel;
      cancel.set_job_id(started.id());
      v1::Job answer;
      ASSERT_TRUE(jobs_->CancelJob(Context().get(), cancel, &answer).ok());
      cancel_sent = true;
    }
  }
  ASSERT_TRUE(updates->Finish().ok());
  ASSERT_TRUE(cancel_sent);
  ASSERT_FALSE(seen.empty());
  const v1::Job& last = seen.back();
  EXPECT_EQ(last.state(), v1::Job::CANCELLED);
  EXPECT_THAT(last.message(), HasSubstr("cancelled after"));
  ASSERT_TRUE(last.has_result());
  EXPECT_GE(last.result().steps(), 1u);
  EXPECT_LT(last.result().steps(), 6u);
  ASSERT_TRUE(last.result().has_library_version());
  EXPECT_EQ(last.result().library_version(), 1 + last.result().steps());  // version 1: the initial library
  // Updates came in order of progress.
  for (size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i].progress(), seen[i - 1].progress());

  // Each completed step is on record, and its library is a stored version made by this job.
  const v1::GetGrowthHistoryResponse history = History();
  ASSERT_EQ(history.steps_size(), static_cast<int>(last.result().steps()));
  EXPECT_EQ(history.steps(0).iteration(), 1u);
  EXPECT_NE(history.steps(0).tuned_behaviour_id(), 0);
  EXPECT_NE(history.steps(0).start_behaviour_id(), 0);
  EXPECT_EQ(history.steps(0).counts().collective(), 1u);
  EXPECT_EQ(history.steps(0).label(), v1::LABEL_COLLECTIVE);
  v1::GetLibraryVersionRequest version_request;
  version_request.set_platform(std::string(kSphero));
  v1::LibraryVersion active;
  ASSERT_TRUE(library_->GetLibraryVersion(Context().get(), version_request, &active).ok());
  EXPECT_EQ(active.version(), last.result().library_version());
  EXPECT_EQ(active.origin(), "grow");
  EXPECT_EQ(active.job_id(), started.id());

  ExpectSameAnswer(grpc::Status::OK, GetJob(started.id()), Http("GET", "/v1/jobs/" + started.id()));
  // The run in progress when the job was cancelled was stopped on the gateway.
  EXPECT_TRUE(gateway->WaitFor([](const gateway::GatewaySummary& s) { return s.runs_cancelled > 0; }));
  EXPECT_EQ(gateway->Progress().runs_cancelled, 1);
  ASSERT_TRUE(gateway->Stop().ok());  // after the acknowledgements of everything it sent
  EXPECT_EQ(gateway->summary().spooled_at_exit, 0u);
  // The windows were filed under the runs' tuned behaviours, each once — eight 10-tick windows per
  // completed 20 s run, plus those of the stopped run — and no behaviour of origin TELEMETRY
  // appeared.
  std::uint64_t tuned_windows = 0;
  for (const v1::Behaviour& b : Behaviours()) {
    EXPECT_NE(b.origin(), v1::BEHAVIOUR_ORIGIN_TELEMETRY) << b.name();
    if (b.origin() == v1::BEHAVIOUR_ORIGIN_TUNED) tuned_windows += b.window_count();
  }
  EXPECT_GE(tuned_windows, 8u * last.result().steps());
  EXPECT_EQ(tuned_windows, gateway->summary().acks_accepted);

  // The same gateway without its spool learns from the server where to resume.
  auto again = SpheroGateway(*server_, "sphero-lab", 0);
  ASSERT_TRUE(again->WaitUntilRegistered());
  EXPECT_EQ(again->last_sequence(), gateway->last_sequence());
  EXPECT_GT(again->last_sequence(), 0u);
}

// What a dashboard shows live: the gateway, the run it is doing for the job, its latest frames, the
// ground truth on each window so far and the arena covered — over gRPC and its HTTP twin alike.
TEST_F(GrowthTest, ListGatewaysShowsTheRunInProgressWithItsGroundTruth) {
  auto gateway = SpheroGateway(*server_, "sphero-lab", 5);
  ASSERT_TRUE(gateway->WaitUntilRegistered());
  const v1::Job started = Grow(40.0, 1);
  v1::ListGatewaysRequest request;
  request.set_recent_frames(15);
  v1::ListGatewaysResponse live;
  for (auto deadline = std::chrono::steady_clock::now() + 30s; std::chrono::steady_clock::now() < deadline;) {
    live.Clear();
    ASSERT_TRUE(gateway_->ListGateways(Context().get(), request, &live).ok());
    if (live.gateways_size() == 1 && live.gateways(0).run().frames_received() >= 40) break;
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_EQ(live.gateways_size(), 1);
  const v1::ConnectedGateway& lab = live.gateways(0);
  EXPECT_EQ(lab.gateway_id(), "sphero-lab");
  EXPECT_EQ(lab.platform(), kSphero);
  EXPECT_EQ(lab.robots(), 3);
  EXPECT_GT(lab.connected_at().seconds(), 0);
  const v1::GatewayRun& run = lab.run();
  EXPECT_EQ(run.job_id(), started.id());
  EXPECT_GT(run.behaviour_id(), 0);
  EXPECT_EQ(run.ticks(), 160u);  // 40 s of 0.25 s ticks
  ASSERT_GE(run.frames_received(), 40u);
  ASSERT_EQ(run.recent_frames_size(), 15);
  for (const v1::Frame& frame : run.recent_frames()) EXPECT_EQ(frame.robots_size(), 3);
  EXPECT_LT(run.recent_frames(0).seconds(), run.recent_frames(14).seconds());
  EXPECT_EQ(static_cast<std::uint32_t>(run.windows_size()), run.frames_received() / 10);
  EXPECT_DOUBLE_EQ(run.windows(0).seconds(), 2.5);  // ten 0.25 s ticks
  for (const v1::WindowOrder& window : run.windows()) {
    EXPECT_GE(window.polarisation(), 0.0);
    EXPECT_LE(window.polarisation(), 1.0);
    EXPECT_GT(window.largest_group(), 0.0);
  }
  EXPECT_GT(run.coverage_percent(), 0.0);
  EXPECT_LE(run.coverage_percent(), 100.0);

  const TestHttpResponse http = Http("GET", "/v1/gateways?platform=spherobolt&recent_frames=15");
  ASSERT_EQ(http.status, 200) << http.body;
  const nlohmann::json body = nlohmann::json::parse(http.body);
  ASSERT_EQ(body["gateways"].size(), 1u);
  EXPECT_EQ(body["gateways"][0]["gatewayId"], "sphero-lab");
  EXPECT_EQ(body["gateways"][0]["run"]["recentFrames"].size(), 15u);

  // The same gateway counted for Prometheus, beside the process metrics prometheus-cpp lacks.
  const std::string metrics = Http("GET", "/metrics").body;
  EXPECT_THAT(metrics, HasSubstr("comot_gateways_connected{platform=\"spherobolt\"} 1\n"));
  EXPECT_THAT(metrics, HasSubstr("comot_gateways_connected{platform=\"pioneer3dx\"} 0\n"));
  for (const char* family : {"process_cpu_seconds_total ", "process_resident_memory_bytes ", "process_open_fds ",
                             "process_max_fds ", "process_threads ", "process_start_time_seconds "}) {
    const size_t at = metrics.find(std::string("\n") + family);
    ASSERT_NE(at, std::string::npos) << family;
    EXPECT_GT(std::stod(metrics.substr(at + 1 + std::string(family).size())), 0.0) << family;
  }

  v1::ListGatewaysRequest too_many;
  too_many.set_recent_frames(1001);
  v1::ListGatewaysResponse refused;
  const grpc::Status bad = gateway_->ListGateways(Context().get(), too_many, &refused);
  EXPECT_EQ(bad.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(bad.error_message(), HasSubstr("recent_frames: 1001 is above 1000"));
  ExpectSameAnswer(bad, refused, Http("GET", "/v1/gateways?recent_frames=1001"));
  v1::ListGatewaysRequest unknown;
  unknown.set_platform("roomba");
  const grpc::Status missing = gateway_->ListGateways(Context().get(), unknown, &refused);
  EXPECT_EQ(missing.error_code(), grpc::StatusCode::NOT_FOUND);
  ExpectSameAnswer(missing, refused, Http("GET", "/v1/gateways?platform=roomba"));

  v1::CancelJobRequest cancel;
  cancel.set_job_id(started.id());
  v1::Job answer;
  EXPECT_TRUE(jobs_->CancelJob(Context().get(), cancel, &answer).ok());
  EXPECT_TRUE(gateway->Stop().ok());
}

TEST_F(GrowthTest, AGrowthJobRunsUntilTheLibraryIsBalanced) {
  auto gateway = SpheroGateway(*server_, "sphero-fast", 0);
  ASSERT_TRUE(gateway->WaitUntilRegistered());
  const v1::Job started = Grow(15.0);  // 6 windows, the last two judged after the 10 s transient
  v1::WatchJobRequest watch;
  watch.set_job_id(started.id());
  auto context = Context();
  std::unique_ptr<grpc::ClientReader<v1::Job>> updates = jobs_->WatchJob(context.get(), watch);
  v1::Job last;
  for (v1::Job job; updates->Read(&job);) last = job;
  ASSERT_TRUE(updates->Finish().ok());
  EXPECT_EQ(last.state(), v1::Job::SUCCEEDED) << last.message();
  EXPECT_DOUBLE_EQ(last.progress(), 1.0);
  EXPECT_THAT(last.message(), HasSubstr("balanced after 6 iterations; 0 rejected by the ground truth"));
  EXPECT_EQ(last.result().stop(), "balanced");
  EXPECT_EQ(last.result().rejected(), 0u);
  EXPECT_EQ(last.result().counts().random(), 6u);
  EXPECT_EQ(gateway->Progress().runs_completed, 6);
  const v1::GetGrowthHistoryResponse history = History();
  ASSERT_EQ(history.steps_size(), 6);
  // Every step was judged on the robots; each passed (the run balanced with six), and every third
  // explored a uniform draw instead of a stored random behaviour.
  for (const v1::GrowthStep& step : history.steps()) {
    SCOPED_TRACE("iteration " + std::to_string(step.iteration()));
    ASSERT_TRUE(step.has_ground_truth_share());
    EXPECT_GE(step.ground_truth_share(), 0.5);
    EXPECT_EQ(step.label(), v1::LABEL_COLLECTIVE);
    EXPECT_EQ(step.explored(), step.iteration() % 3 == 0);
    EXPECT_EQ(step.start_behaviour_id() == 0, step.explored());
  }
  EXPECT_EQ(history.steps(5).counts().collective(), 6u);
  EXPECT_EQ(history.steps(5).library_version(), last.result().library_version());
  ExpectSameAnswer(grpc::Status::OK, history, Http("GET", "/v1/platforms/spherobolt/growth"));

  // The tuned behaviours are collective behaviours of the platform now, with their runs' telemetry.
  v1::GetPlatformRequest request;
  request.set_platform(std::string(kSphero));
  v1::Platform platform;
  ASSERT_TRUE(library_->GetPlatform(Context().get(), request, &platform).ok());
  EXPECT_EQ(platform.behaviours().collective(), 6u + 6u);  // the presets and the six tuned ones
  EXPECT_EQ(platform.active_library_version(), last.result().library_version());
  // Each tuned behaviour holds its run's six windows, stored once; the library says so too.
  std::uint64_t tuned_windows = 0;
  for (const v1::Behaviour& b : Behaviours()) {
    if (b.origin() == v1::BEHAVIOUR_ORIGIN_TUNED) {
      EXPECT_EQ(b.window_count(), 6u) << b.name();
      tuned_windows += b.window_count();
    }
    EXPECT_NE(b.origin(), v1::BEHAVIOUR_ORIGIN_TELEMETRY) << b.name();
  }
  EXPECT_TRUE(gateway->WaitFor([&](const gateway::GatewaySummary& s) { return s.acks_accepted == tuned_windows; }));
  EXPECT_EQ(gateway->Progress().acks_accepted, tuned_windows);
  EXPECT_EQ(platform.window_count(), 6u + tuned_windows);
  v1::GetLibraryVersionRequest version_request;
  version_request.set_platform(std::string(kSphero));
  v1::LibraryVersion active;
  ASSERT_TRUE(library_->GetLibraryVersion(Context().get(), version_request, &active).ok());
  EXPECT_EQ(active.window_count(), 6u + tuned_windows);
  EXPECT_EQ(active.balance(), "class_balanced");
  EXPECT_GT(active.metrics().robot_rows(), 0u);
}

TEST_F(GrowthTest, ShutdownInterruptsTheJobAndEndsEveryStream) {
  auto gateway = SpheroGateway(*server_, "sphero-slow", 12.5);
  ASSERT_TRUE(gateway->WaitUntilRegistered());
  const v1::Job started = Grow(60.0);
  v1::WatchJobRequest watch;
  watch.set_job_id(started.id());
  auto context = Context();
  std::unique_ptr<grpc::ClientReader<v1::Job>> updates = jobs_->WatchJob(context.get(), watch);
  v1::Job job;
  ASSERT_TRUE(updates->Read(&job));
  // The first run (60 s of robot time, 4.8 s at 12.5 × real time) is on the robots.
  ASSERT_TRUE(gateway->WaitFor([](const gateway::GatewaySummary& s) { return s.windows_produced > 0; }));

  const auto before = std::chrono::steady_clock::now();
  server_->Shutdown(std::chrono::seconds(10));
  EXPECT_LT(std::chrono::steady_clock::now() - before, 3s);  // nothing waited for the grace period
  while (updates->Read(&job)) {
  }
  EXPECT_EQ(job.state(), v1::Job::INTERRUPTED);
  updates->Finish();
  // The server ended the connection, so the gateway stopped the run it was doing.
  EXPECT_TRUE(gateway->WaitFor([](const gateway::GatewaySummary& s) { return s.runs_cancelled == 1; }));
  EXPECT_EQ(gateway->Progress().runs_completed, 0);

  // After a restart the job is still there, interrupted.
  server_.reset();
  StartServer();
  EXPECT_EQ(GetJob(started.id()).state(), v1::Job::INTERRUPTED);
}

}  // namespace
}  // namespace comot::server::testing
