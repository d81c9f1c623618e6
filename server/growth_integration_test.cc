// Library growth end to end: a simulated gateway — a real gRPC client that Connects, registers a
// Sphero swarm, runs each RunJob on the simulated SpheroSwarm and streams its telemetry back — serves
// growth jobs that are watched over WatchJob, cancelled, run to balance, and stopped by a shutdown.
#include <atomic>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <set>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/comotd_test_support.h"

namespace comot::server::testing {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

// How a gateway names the configuration of its windows.
enum class WindowTag {
  kBehaviourId,  // the RunJob's behaviour_id, as the contract asks
  kParams,       // the run's parameters in full
  kNothing,      // neither: the server files them under the run in progress
};

// A Sphero gateway over GatewayService.Connect. One thread reads the server's messages; another
// runs the jobs, streaming each run's windows (paced by `window_wall_time`, the robots' time
// compressed) and then its RunResult — CANCELLED, early, when the server sends CancelRun.
class SimulatedGateway {
 public:
  SimulatedGateway(v1::GatewayService::Stub& stub, std::string id, std::chrono::milliseconds window_wall_time,
                   std::uint64_t first_sequence = 1, WindowTag tag = WindowTag::kBehaviourId)
      : id_(std::move(id)), window_wall_time_(window_wall_time), tag_(tag), next_sequence_(first_sequence),
        context_(Context(kToken, std::chrono::seconds(60))), stream_(stub.Connect(context_.get())) {}

  ~SimulatedGateway() { Disconnect(); }

  // Registers and waits for the answer; starts serving run jobs.
  std::optional<v1::Registered> Register(std::string platform = std::string(kSphero), std::uint32_t robots = 3) {
    v1::GatewayMessage hello;
    v1::Register* r = hello.mutable_register_();
    r->set_gateway_id(id_);
    r->set_platform(std::move(platform));
    r->set_robots(robots);
    r->set_arena_width(200);
    r->set_arena_height(200);
    r->set_software("comot-test-gateway sphero");
    if (!stream_->Write(hello)) return std::nullopt;
    v1::ServerMessage answer;
    if (!stream_->Read(&answer) || !answer.has_registered()) return std::nullopt;
    reader_ = std::thread([this] { ReadMessages(); });
    runner_ = std::thread([this] { RunJobs(); });
    return answer.registered();
  }

  // Half-closes, waits for both threads and returns how the stream ended.
  grpc::Status Disconnect() {
    if (finished_) return status_;
    finished_ = true;
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    changed_.notify_all();
    if (runner_.joinable()) runner_.join();
    stream_->WritesDone();
    if (reader_.joinable()) reader_.join();
    status_ = stream_->Finish();
    return status_;
  }

  int runs() const { return runs_; }
  int cancelled_runs() const { return cancelled_runs_; }
  int accepted_windows() const { return accepted_; }
  std::uint64_t last_sequence() const { return next_sequence_ - 1; }

 private:
  void ReadMessages() {
    for (v1::ServerMessage message; stream_->Read(&message);) {
      if (message.has_ack()) {
        if (message.ack().result() == v1::WindowAck::ACCEPTED) ++accepted_;
        EXPECT_NE(message.ack().result(), v1::WindowAck::REJECTED) << message.ack().message();
      } else if (message.has_run_job()) {
        std::lock_guard lock(mutex_);
        jobs_.push_back(message.run_job());
        changed_.notify_all();
      } else if (message.has_cancel_run()) {
        std::lock_guard lock(mutex_);
        cancelled_.insert(message.cancel_run().run_id());
      }
    }
    std::lock_guard lock(mutex_);
    stopping_ = true;
    changed_.notify_all();
  }

  void RunJobs() {
    for (;;) {
      v1::RunJob job;
      {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return stopping_ || !jobs_.empty(); });
        if (stopping_) return;
        job = jobs_.front();
        jobs_.pop_front();
      }
      Run(job);
    }
  }

  void Run(const v1::RunJob& job) {
    Result<SwarmParams> params = ParamsFromProto(job.params(), "params");
    ASSERT_TRUE(params.ok()) << params.status().message();
    EXPECT_TRUE(job.reset());
    SpheroSwarm swarm;
    swarm.Reset(job.seed());
    const int ticks = static_cast<int>(std::lround(job.seconds() / 0.25));
    const std::vector<TrajectoryFrame> frames = swarm.Run(*params, ticks).frames;
    v1::RunResult result;
    result.set_run_id(job.run_id());
    result.set_first_sequence(next_sequence_);
    for (size_t start = 0; start < frames.size(); start += job.window_ticks()) {
      std::this_thread::sleep_for(window_wall_time_);
      if (Cancelled(job.run_id())) {
        result.set_last_sequence(next_sequence_ - 1);
        result.set_outcome(v1::RunResult::CANCELLED);
        v1::GatewayMessage message;
        *message.mutable_run_result() = result;
        if (stream_->Write(message)) ++cancelled_runs_;
        return;
      }
      v1::GatewayMessage message;
      v1::TelemetryWindow* window = message.mutable_window();
      window->set_gateway_id(id_);
      window->set_sequence(next_sequence_++);
      window->set_platform(std::string(kSphero));
      if (tag_ == WindowTag::kBehaviourId) window->set_behaviour_id(job.behaviour_id());
      if (tag_ == WindowTag::kParams) *window->mutable_params() = job.params();
      const size_t end = std::min(frames.size(), start + job.window_ticks());
      AddFrames({frames.begin() + static_cast<std::ptrdiff_t>(start), frames.begin() + static_cast<std::ptrdiff_t>(end)},
                window->mutable_frames());
      if (!stream_->Write(message)) return;
    }
    result.set_last_sequence(next_sequence_ - 1);
    result.set_outcome(v1::RunResult::COMPLETED);
    result.set_seconds(job.seconds());
    v1::GatewayMessage message;
    *message.mutable_run_result() = result;
    if (stream_->Write(message)) ++runs_;
  }

  bool Cancelled(const std::string& run_id) {
    std::lock_guard lock(mutex_);
    return cancelled_.contains(run_id);
  }

  const std::string id_;
  const std::chrono::milliseconds window_wall_time_;
  const WindowTag tag_;
  std::atomic<std::uint64_t> next_sequence_;
  std::unique_ptr<grpc::ClientContext> context_;
  std::unique_ptr<grpc::ClientReaderWriter<v1::GatewayMessage, v1::ServerMessage>> stream_;
  std::thread reader_, runner_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<v1::RunJob> jobs_;
  std::set<std::string> cancelled_;
  bool stopping_ = false;
  std::atomic<int> runs_{0};
  std::atomic<int> cancelled_runs_{0};
  std::atomic<int> accepted_{0};
  bool finished_ = false;
  grpc::Status status_;
};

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
  SimulatedGateway roomba(*gateway_, "roomba-1", 0ms);
  EXPECT_FALSE(roomba.Register("roomba").has_value());
  EXPECT_EQ(roomba.Disconnect().error_code(), grpc::StatusCode::NOT_FOUND);
  SimulatedGateway four(*gateway_, "four", 0ms);
  EXPECT_FALSE(four.Register(std::string(kSphero), 4).has_value());
  EXPECT_THAT(four.Disconnect().error_message(), HasSubstr("robots: gateway four drives 4 robots"));
}

// The "2-minute growth job": six tuned behaviours of 20 s robot time each. The gateway
// streams each run 50× faster than real time, so progress shows within a second and the job is
// cancelled long before it could end.
TEST_F(GrowthTest, AGrowthJobReportsProgressAndCanBeCancelled) {
  SimulatedGateway gateway(*gateway_, "sphero-lab", 50ms, 1, WindowTag::kNothing);
  const std::optional<v1::Registered> registered = gateway.Register();
  ASSERT_TRUE(registered.has_value());
  EXPECT_EQ(registered->last_acknowledged_sequence(), 0u);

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
      for (int i = 0; i < 500 && gateway.accepted_windows() <= 8; ++i) std::this_thread::sleep_for(10ms);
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
  EXPECT_GT(gateway.accepted_windows(), 0);
  // The run in progress when the job was cancelled was stopped on the gateway.
  for (int i = 0; i < 500 && gateway.cancelled_runs() == 0; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(gateway.cancelled_runs(), 1);
  // Untagged windows were filed under the runs' tuned behaviours, each once — eight 10-tick windows
  // per completed 20 s run, plus those of the stopped run — and no behaviour of origin TELEMETRY
  // appeared.
  std::uint64_t tuned_windows = 0;
  for (const v1::Behaviour& b : Behaviours()) {
    EXPECT_NE(b.origin(), v1::BEHAVIOUR_ORIGIN_TELEMETRY) << b.name();
    if (b.origin() == v1::BEHAVIOUR_ORIGIN_TUNED) tuned_windows += b.window_count();
  }
  EXPECT_GE(tuned_windows, 8u * last.result().steps());
  EXPECT_EQ(tuned_windows, static_cast<std::uint64_t>(gateway.accepted_windows()));

  // A reconnecting gateway learns where to resume.
  ASSERT_TRUE(gateway.Disconnect().ok());
  SimulatedGateway again(*gateway_, "sphero-lab", 0ms, gateway.last_sequence() + 1);
  const std::optional<v1::Registered> resumed = again.Register();
  ASSERT_TRUE(resumed.has_value());
  EXPECT_EQ(resumed->last_acknowledged_sequence(), gateway.last_sequence());
}

TEST_F(GrowthTest, AGrowthJobRunsUntilTheLibraryIsBalanced) {
  SimulatedGateway gateway(*gateway_, "sphero-fast", 0ms);
  ASSERT_TRUE(gateway.Register().has_value());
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
  EXPECT_EQ(gateway.runs(), 6);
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
  EXPECT_EQ(tuned_windows, static_cast<std::uint64_t>(gateway.accepted_windows()));
  EXPECT_EQ(platform.window_count(), 6u + tuned_windows);
  v1::GetLibraryVersionRequest version_request;
  version_request.set_platform(std::string(kSphero));
  v1::LibraryVersion active;
  ASSERT_TRUE(library_->GetLibraryVersion(Context().get(), version_request, &active).ok());
  EXPECT_EQ(active.window_count(), 6u + tuned_windows);
  EXPECT_EQ(active.balance(), "class_balanced");
  EXPECT_GT(active.metrics().robot_rows(), 0u);
}

TEST_F(GrowthTest, ShutdownCancelsTheJobAndEndsEveryStream) {
  SimulatedGateway gateway(*gateway_, "sphero-slow", 200ms);
  ASSERT_TRUE(gateway.Register().has_value());
  const v1::Job started = Grow(60.0);
  v1::WatchJobRequest watch;
  watch.set_job_id(started.id());
  auto context = Context();
  std::unique_ptr<grpc::ClientReader<v1::Job>> updates = jobs_->WatchJob(context.get(), watch);
  v1::Job job;
  ASSERT_TRUE(updates->Read(&job));

  const auto before = std::chrono::steady_clock::now();
  server_->Shutdown(std::chrono::seconds(10));
  EXPECT_LT(std::chrono::steady_clock::now() - before, 3s);  // nothing waited for the grace period
  while (updates->Read(&job)) {
  }
  EXPECT_EQ(job.state(), v1::Job::CANCELLED);
  updates->Finish();
  EXPECT_FALSE(gateway.Disconnect().ok());  // the server ended the connection

  // After a restart the job is still there, cancelled.
  server_.reset();
  StartServer();
  EXPECT_EQ(GetJob(started.id()).state(), v1::Job::CANCELLED);
}

}  // namespace
}  // namespace comot::server::testing
