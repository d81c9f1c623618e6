// JobRunner: growth jobs on a simulated Sphero gateway — to balance, cancelled midway, failed by a
// disconnect, refused at an iteration's last write — and what survives a restart or a shutdown.
#include "server/core/job_runner.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <nlohmann/json.hpp>

#include "engine/recognition/ground_truth.h"
#include "server/core/core_test_support.h"
#include "server/core/stored_frames.h"

namespace comot {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

bool Final(const JobRecord& job) {
  return job.state == "succeeded" || job.state == "failed" || job.state == "cancelled";
}

// A latch the test opens once: gateway hooks wait on it.
class Gate {
 public:
  void Open() {
    std::lock_guard lock(mutex_);
    open_ = true;
    opened_.notify_all();
  }
  void Wait() {
    std::unique_lock lock(mutex_);
    opened_.wait(lock, [&] { return open_; });
  }

 private:
  std::mutex mutex_;
  std::condition_variable opened_;
  bool open_ = false;
};

// Records what the core reports, as the server's metrics would.
class RecordingObserver : public CoreObserver {
 public:
  void OnActiveLibrary(std::string_view platform, int version, int random, int collective) override {
    std::lock_guard lock(mutex);
    libraries.push_back(std::string(platform) + " v" + std::to_string(version) + " " + std::to_string(random) + "+" +
                        std::to_string(collective));
  }
  void OnJobState(std::string_view kind, std::string_view from, std::string_view to) override {
    std::lock_guard lock(mutex);
    jobs.push_back(std::string(kind) + ":" + std::string(from) + "->" + std::string(to));
  }
  std::mutex mutex;
  std::vector<std::string> libraries, jobs;
};

class GrowthTest : public CoreTest {
 protected:
  void SetUp() override {
    ServiceCoreOptions options;
    options.observer = &observer_;
    Restart(options);
    IngestPresetWindows("random");
  }

  RecordingObserver observer_;

  // Verified growth (the default) judges each run after the ground truth's 10 s transient: 15 s
  // runs give it two windows.
  GrowthRequest Request() {
    GrowthRequest request;
    request.run_seconds = 15.0;
    return request;
  }
  GrowthRequest PaperRequest() {
    GrowthRequest request = Request();
    request.verification = GrowthVerification::kNone;
    return request;
  }

  // Watches the job until it ends, as a front end streaming it would.
  JobRecord WaitUntilFinal(const std::string& id) {
    std::optional<JobRecord> seen;
    for (int i = 0; i < 2000; ++i) {
      Result<JobRecord> job = core().jobs().WaitForJobChange(id, seen, 10s);
      EXPECT_TRUE(job.ok()) << job.status().message();
      if (!job.ok() || Final(*job)) return job.ok() ? *job : JobRecord{};
      seen = *job;
    }
    ADD_FAILURE() << "job " << id << " did not finish";
    return *seen;
  }

  size_t Versions() { return core().libraries().ListLibraryVersions(kSphero)->size(); }
  size_t GrowthRows() { return core().libraries().GrowthHistory(kSphero)->size(); }
  std::int64_t Windows() { return core().platforms().GetPlatform(kSphero)->window_count; }
  size_t Behaviours() { return core().platforms().ListBehaviours(kSphero)->size(); }

  // Every growth row names a stored version of the job, and every version but the first has a row.
  // Each tuned behaviour's one window is stored once, under it; `unfinished_runs` behaviours were
  // stored for runs whose iteration never completed.
  void ExpectWholeIterations(const std::string& job_id, size_t unfinished_runs = 0) {
    const std::vector<LibraryVersionInfo> versions = *core().libraries().ListLibraryVersions(kSphero);
    const std::vector<GrowthRecord> rows = *core().libraries().GrowthHistory(kSphero);
    ASSERT_EQ(rows.size() + 1, versions.size());
    for (size_t i = 0; i < versions.size(); ++i) {
      EXPECT_EQ(versions[i].record.origin, "grow");
      EXPECT_EQ(versions[i].record.job_id, job_id);
      if (i > 0) {
        EXPECT_EQ(rows[i - 1].library_version, versions[i].record.version);
        EXPECT_EQ(rows[i - 1].iteration, static_cast<int>(i));
      }
    }
    EXPECT_EQ(Windows(), static_cast<std::int64_t>(6 + rows.size()));
    EXPECT_EQ(Behaviours(), 12 + rows.size() + unfinished_runs);
    for (const GrowthRecord& row : rows) {
      const auto tuned_id = nlohmann::json::parse(row.metrics_json)["tuned_behaviour_id"].get<std::int64_t>();
      EXPECT_EQ(store().GetBehaviour(tuned_id)->window_count, 1) << "iteration " << row.iteration;
      EXPECT_EQ(store().GetBehaviour(tuned_id)->label, row.label) << "iteration " << row.iteration;
    }
    // A run whose iteration never completed keeps its behaviour unlabelled, out of every library.
    EXPECT_EQ(core().platforms().GetPlatform(kSphero)->behaviours.unlabelled, static_cast<int>(unfinished_runs));
    for (size_t i = 1; i < versions.size(); ++i) {
      EXPECT_EQ(versions[i].record.window_count, static_cast<std::int64_t>(6 + i)) << "version " << i + 1;
    }
  }
};

TEST_F(GrowthTest, StartingChecksItsPreconditions) {
  EXPECT_THAT(core().jobs().StartGrowth(kSphero, Request()).status().message(),
              HasSubstr("no gateway connected for platform spherobolt"));
  SimulatedSpheroGateway gateway(core());
  GrowthRequest bad = Request();
  bad.run_seconds = 0;
  EXPECT_THAT(core().jobs().StartGrowth(kSphero, bad).status().message(), HasSubstr("run_seconds"));
  bad = Request();
  bad.run_seconds = 4097 * 0.25;
  EXPECT_THAT(core().jobs().StartGrowth(kSphero, bad).status().message(), HasSubstr("4096 frames"));
  bad = Request();
  bad.max_steps = 0;
  EXPECT_THAT(core().jobs().StartGrowth(kSphero, bad).status().message(), HasSubstr("max_steps must be within"));
  bad = Request();
  bad.initial_random_behaviours = 1001;
  EXPECT_THAT(core().jobs().StartGrowth(kSphero, bad).status().message(),
              HasSubstr("initial_random_behaviours must be within [0, 1000]"));
  bad = Request();
  bad.options.view = FeatureView::kRecognition7;
  EXPECT_THAT(core().jobs().StartGrowth(kSphero, bad).status().message(), HasSubstr("options.view"));
  EXPECT_EQ(core().jobs().StartGrowth("roomba", Request()).status().code(), Status::Code::kNotFound);

  PlatformDescription empty = SpheroPlatform();
  empty.name = "empty";
  ASSERT_TRUE(core().platforms().CreatePlatform(empty).ok());
  Result<std::shared_ptr<GatewaySession>> empty_gateway = core().gateways().Register({"e", "empty", 3, 200, 200});
  ASSERT_TRUE(empty_gateway.ok());
  const Status no_data = core().jobs().StartGrowth("empty", Request()).status();
  EXPECT_EQ(no_data.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(no_data.message(), HasSubstr("no behaviour labelled random with telemetry"));
  EXPECT_THAT(no_data.message(), HasSubstr("set initial_random_behaviours"));
  EXPECT_TRUE(core().jobs().ListJobs()->empty());
}

TEST_F(GrowthTest, ThePapersLoopTunesEveryRandomBehaviourUntilTheCountsBalance) {
  std::vector<double> progress_at_run;  // the job's progress whenever the gateway is asked to run
  std::string job_id;
  std::vector<RunJob> runs;
  SimulatedSpheroGateway gateway(core(), [&](const RunJob& job, int, GatewaySession&) {
    progress_at_run.push_back(core().jobs().GetJob(job.job_id)->progress);
    runs.push_back(job);
    return true;
  });
  Result<JobRecord> started = core().jobs().StartGrowth(kSphero, PaperRequest());
  ASSERT_TRUE(started.ok()) << started.status().message();
  job_id = started->id;
  EXPECT_EQ(started->kind, "grow");
  EXPECT_EQ(started->state, "queued");

  const JobRecord done = WaitUntilFinal(job_id);
  EXPECT_EQ(done.state, "succeeded") << done.message;
  EXPECT_EQ(done.progress, 1.0);
  EXPECT_THAT(done.message, HasSubstr("balanced after 6 iterations"));
  const nlohmann::json result = nlohmann::json::parse(done.result_json);
  EXPECT_EQ(result["library_version"], 7);
  EXPECT_EQ(result["steps"], 6);
  EXPECT_EQ(result["balanced"], true);
  EXPECT_EQ(progress_at_run, (std::vector<double>{0, 1 / 6.0, 2 / 6.0, 3 / 6.0, 4 / 6.0, 5 / 6.0}));
  // Each run names the tuned behaviour it runs, stored before the run with exactly its parameters.
  for (const RunJob& run : runs) {
    Result<BehaviourRecord> behaviour = store().GetBehaviour(run.behaviour_id);
    ASSERT_TRUE(behaviour.ok()) << run.run_id;
    EXPECT_EQ(behaviour->origin, "tuned");
    EXPECT_EQ(behaviour->params.values, run.params.values);
  }

  EXPECT_EQ(Versions(), 7u);
  ExpectWholeIterations(job_id);
  Result<LibraryVersionDetail> last = core().libraries().GetLibraryVersion(kSphero, std::nullopt);
  EXPECT_EQ(last->info.record.version, 7);
  EXPECT_EQ(last->library->random_behaviours, 6);
  EXPECT_EQ(last->library->collective_behaviours, 6);
  const std::vector<GrowthRecord> rows = *core().libraries().GrowthHistory(kSphero);
  EXPECT_EQ(rows.back().random_count, 6);
  EXPECT_EQ(rows.back().collective_count, 6);
  const nlohmann::json metrics = nlohmann::json::parse(rows.front().metrics_json);
  EXPECT_EQ(metrics["tuned_from"], "SR1");
  EXPECT_EQ(metrics["tuned_from_behaviour_id"], Behaviour(kSphero, "SR1").id);
  EXPECT_TRUE(metrics["tuned_params"].contains("Vmax"));
  Result<BehaviourRecord> tuned = store().GetBehaviour(metrics["tuned_behaviour_id"].get<std::int64_t>());
  ASSERT_TRUE(tuned.ok());
  EXPECT_EQ(tuned->origin, "tuned");
  EXPECT_EQ(tuned->label, "collective");
  EXPECT_TRUE(Validate(SpheroPlatform(), tuned->params).ok());
  EXPECT_EQ(core().platforms().GetPlatform(kSphero)->behaviours.collective, 12);
  // The worker tells the observer right after the store has the final state, which is what
  // WaitUntilFinal sees, so give it a moment.
  for (int i = 0; i < 500; ++i) {
    {
      std::lock_guard lock(observer_.mutex);
      if (observer_.jobs.size() >= 3) break;
    }
    std::this_thread::sleep_for(10ms);
  }
  {
    std::lock_guard lock(observer_.mutex);
    EXPECT_EQ(observer_.jobs,
              (std::vector<std::string>{"grow:->queued", "grow:queued->running", "grow:running->succeeded"}));
    ASSERT_EQ(observer_.libraries.size(), 7u);
    EXPECT_EQ(observer_.libraries.front(), "spherobolt v1 6+0");
    EXPECT_EQ(observer_.libraries.back(), "spherobolt v7 6+6");
  }

  // Jobs and what they built survive a restart.
  Restart();
  EXPECT_EQ(core().jobs().GetJob(job_id)->state, "succeeded");
  EXPECT_EQ(Versions(), 7u);
  EXPECT_EQ(GrowthRows(), 6u);
  ASSERT_EQ(core().jobs().ListJobs("succeeded")->size(), 1u);
}

// The default loop: each tuned behaviour is stored unlabelled, run, judged by the ground truth on
// its own telemetry and labelled with that verdict in the iteration's transaction; the history
// keeps the verdict beside the library's own opinion, and every third step explores.
TEST_F(GrowthTest, VerifiedGrowthLabelsEachTunedBehaviourByTheGroundTruthOfItsRun) {
  SimulatedSpheroGateway gateway(core());
  Result<JobRecord> started = core().jobs().StartGrowth(kSphero, Request());
  ASSERT_TRUE(started.ok()) << started.status().message();
  EXPECT_EQ(nlohmann::json::parse(started->spec_json)["verification"], "ground_truth");
  const JobRecord done = WaitUntilFinal(started->id);
  ASSERT_EQ(done.state, "succeeded") << done.message;
  ExpectWholeIterations(started->id);

  Result<GroundTruth> judge = GroundTruth::For(SpheroPlatform());
  ASSERT_TRUE(judge.ok());
  const std::vector<GrowthRecord> rows = *core().libraries().GrowthHistory(kSphero);
  ASSERT_FALSE(rows.empty());
  int rejected = 0, collective = 0;
  for (const GrowthRecord& row : rows) {
    SCOPED_TRACE("iteration " + std::to_string(row.iteration));
    const nlohmann::json metrics = nlohmann::json::parse(row.metrics_json);
    // The verdict is the ground truth's on the stored window, recomputed here from the store.
    const std::vector<TelemetryWindow> windows =
        *store().ListWindows(kSphero, metrics["tuned_behaviour_id"].get<std::int64_t>());
    ASSERT_EQ(windows.size(), 1u);
    Result<Trajectory> run = DecodeWindowTrajectory(windows[0]);
    ASSERT_TRUE(run.ok());
    const BehaviourVerdict verdict = judge->JudgeBehaviour(*run);
    ASSERT_TRUE(row.ground_truth_share.has_value());
    EXPECT_DOUBLE_EQ(*row.ground_truth_share, verdict.collective_share());
    EXPECT_EQ(row.label, verdict.collective ? "collective" : "random");
    EXPECT_EQ(row.explored, row.iteration % 3 == 0);
    EXPECT_EQ(metrics["tuned_from"] == "uniform draw", row.explored);
    EXPECT_EQ(row.library_structured_fraction, metrics["tuned_structured_fraction"].get<double>());
    (verdict.collective ? collective : rejected) += 1;
    EXPECT_EQ(row.collective_count, collective);  // the library counts only what passed
    EXPECT_EQ(row.random_count, 6 + rejected);
  }
  const nlohmann::json result = nlohmann::json::parse(done.result_json);
  EXPECT_EQ(result["rejected"], rejected);
  EXPECT_THAT(done.message, HasSubstr(std::to_string(rejected) + " rejected by the ground truth"));
  // Grounded transfer tunes Sphero behaviours that swarm (docs/results.md): this run balances.
  EXPECT_EQ(result["stop"], "balanced") << done.message;
  EXPECT_GT(collective, 0);
  EXPECT_EQ(core().platforms().GetPlatform(kSphero)->behaviours.collective, 6 + collective);
}

TEST_F(GrowthTest, VerifiedGrowthNeedsCriteriaAndRunsLongEnoughToJudge) {
  SimulatedSpheroGateway gateway(core());
  GrowthRequest short_runs = Request();
  short_runs.run_seconds = 12.0;  // the 10 s transient plus less than one 2.5 s window
  const Status too_short = core().jobs().StartGrowth(kSphero, short_runs).status();
  EXPECT_EQ(too_short.code(), Status::Code::kInvalidArgument);
  EXPECT_THAT(too_short.message(), HasSubstr("must last at least 12.5 s"));
  short_runs.verification = GrowthVerification::kNone;  // the paper's loop judges nothing
  Result<JobRecord> unverified = core().jobs().StartGrowth(kSphero, short_runs);
  ASSERT_TRUE(unverified.ok()) << unverified.status().message();
  EXPECT_EQ(WaitUntilFinal(unverified->id).state, "succeeded");

  PlatformDescription unjudged = SpheroPlatform();
  unjudged.name = "unjudged";
  unjudged.collective = CollectiveCriteria{};
  ASSERT_TRUE(core().platforms().CreatePlatform(unjudged).ok());
  const Status no_criteria = core().jobs().StartGrowth("unjudged", Request()).status();
  EXPECT_EQ(no_criteria.code(), Status::Code::kFailedPrecondition);
  EXPECT_THAT(no_criteria.message(), HasSubstr("describe its collective criteria or ask for verification none"));
  EXPECT_EQ(core().jobs().ListJobs()->size(), 1u);
}

TEST_F(GrowthTest, ACancelledJobKeepsTheIterationsItStored) {
  Gate released;
  SimulatedSpheroGateway gateway(core(), [&](const RunJob&, int run, GatewaySession&) {
    if (run == 3) released.Wait();  // hold the third run until the test has cancelled
    return run != 3;
  });
  Result<JobRecord> started = core().jobs().StartGrowth(kSphero, Request());
  ASSERT_TRUE(started.ok()) << started.status().message();
  while (gateway.runs() < 3) std::this_thread::sleep_for(1ms);
  EXPECT_EQ(core().jobs().StartGrowth(kSphero, Request()).status().code(), Status::Code::kFailedPrecondition);

  Result<JobRecord> cancelling = core().jobs().CancelJob(started->id);
  ASSERT_TRUE(cancelling.ok()) << cancelling.status().message();
  const JobRecord done = WaitUntilFinal(started->id);
  released.Open();
  EXPECT_EQ(done.state, "cancelled");
  EXPECT_THAT(done.message, HasSubstr("cancelled after 2 iterations"));
  EXPECT_DOUBLE_EQ(done.progress, 2 / 6.0);
  EXPECT_EQ(Versions(), 3u);
  ExpectWholeIterations(started->id, /*unfinished_runs=*/1);
  // The gateway had taken the third run, so it was told to stop it.
  for (int i = 0; i < 500 && gateway.cancellations() == 0; ++i) std::this_thread::sleep_for(10ms);
  EXPECT_EQ(gateway.cancellations(), 1);
  EXPECT_EQ(core().jobs().CancelJob(started->id).status().code(), Status::Code::kFailedPrecondition);
  EXPECT_EQ(core().jobs().CancelJob("nope").status().code(), Status::Code::kNotFound);
}

TEST_F(GrowthTest, AGatewayThatLeavesMidRunFailsTheJobAndKeepsTheVersionsSoFar) {
  SimulatedSpheroGateway gateway(core(), [&](const RunJob&, int run, GatewaySession& session) {
    if (run == 2) session.Close();
    return run != 2;
  });
  Result<JobRecord> started = core().jobs().StartGrowth(kSphero, Request());
  ASSERT_TRUE(started.ok()) << started.status().message();
  const JobRecord done = WaitUntilFinal(started->id);
  EXPECT_EQ(done.state, "failed");
  EXPECT_THAT(done.message, HasSubstr("disconnected during run"));
  EXPECT_EQ(Versions(), 2u);
  ExpectWholeIterations(started->id, /*unfinished_runs=*/1);
  EXPECT_EQ(nlohmann::json::parse(done.result_json)["library_version"], 2);
}

TEST_F(GrowthTest, AnIterationWhoseStoreFailsMidwayLeavesNoPartialRows) {
  // While the second tuned behaviour runs, another writer ends the job in the store: the iteration's
  // transaction stores its version and growth row, then fails on the job's progress (a finished job
  // no longer changes), and must take the version and the row back with it.
  std::string job_id;
  SimulatedSpheroGateway gateway(core(), [&](const RunJob& job, int run, GatewaySession&) {
    if (run == 2) {
      JobUpdate ended;
      ended.state = "failed";
      ended.message = "ended by another writer";
      EXPECT_TRUE(store().UpdateJob(job.job_id, ended).ok());
    }
    return true;
  });
  Result<JobRecord> started = core().jobs().StartGrowth(kSphero, Request());
  ASSERT_TRUE(started.ok()) << started.status().message();
  const JobRecord done = WaitUntilFinal(started->id);
  EXPECT_EQ(done.state, "failed");
  EXPECT_EQ(done.message, "ended by another writer");
  EXPECT_EQ(Versions(), 2u);  // the initial library and iteration 1
  EXPECT_EQ(GrowthRows(), 1u);
  EXPECT_EQ(**store().ActiveVersion(kSphero), 2);
  // The run's behaviour and window were stored as they came (acknowledged data stays).
  EXPECT_EQ(Windows(), 6 + 2);
  EXPECT_EQ(Behaviours(), 14u);
}

TEST_F(GrowthTest, GrowthCanDrawItsOwnRandomBehavioursOnAnEmptyPlatform) {
  PlatformDescription fresh = SpheroPlatform();
  fresh.name = "fresh";
  ASSERT_TRUE(core().platforms().CreatePlatform(fresh).ok());
  std::vector<RunJob> runs;
  std::mutex runs_mutex;
  Result<std::shared_ptr<GatewaySession>> session = core().gateways().Register({"fresh-gw", "fresh", 3, 200, 200});
  ASSERT_TRUE(session.ok());
  std::atomic<bool> stop{false};
  std::thread gateway([&] {
    for (int run = 1; !stop; ) {
      std::optional<RunJob> job = NextRunJob(**session, 20ms);
      if (!job) continue;
      TelemetryWindowInput window;
      window.gateway_id = "fresh-gw";
      window.sequence = run++;
      window.platform = "fresh";
      window.behaviour_id = job->behaviour_id;
      window.frames = RecordSphero(job->params, job->ticks, job->seed).frames;
      EXPECT_TRUE(core().telemetry().IngestWindow(window).ok());
      {
        std::lock_guard lock(runs_mutex);
        runs.push_back(*job);
      }
      EXPECT_TRUE((*session)->CompleteRun(job->run_id, std::move(window.frames)).ok());
    }
  });
  GrowthRequest request = Request();
  request.initial_random_behaviours = 3;
  request.seed = 9;
  Result<JobRecord> started = core().jobs().StartGrowth("fresh", request);
  ASSERT_TRUE(started.ok()) << started.status().message();
  const JobRecord done = WaitUntilFinal(started->id);
  stop = true;
  gateway.join();
  EXPECT_EQ(done.state, "succeeded") << done.message;
  EXPECT_THAT(done.message, HasSubstr("balanced after 3 iterations"));

  std::lock_guard lock(runs_mutex);
  ASSERT_EQ(runs.size(), 6u);  // three drawn, then three tuned
  for (size_t i = 0; i < runs.size(); ++i) {
    Result<BehaviourRecord> b = store().GetBehaviour(runs[i].behaviour_id);
    ASSERT_TRUE(b.ok());
    EXPECT_EQ(b->origin, i < 3 ? "sampled" : "tuned") << i;
    EXPECT_EQ(b->label, i < 3 ? "random" : "collective") << i;
    EXPECT_EQ(b->params.values, runs[i].params.values);
    EXPECT_TRUE(Validate(fresh, b->params).ok());
    EXPECT_EQ(b->window_count, 1);
  }
  EXPECT_NE(runs[0].params.values, runs[1].params.values);
  Result<PlatformInfo> info = core().platforms().GetPlatform("fresh");
  EXPECT_EQ(info->behaviours.random, 3);
  EXPECT_EQ(info->behaviours.collective, 3);
  EXPECT_EQ(info->window_count, 6);
  const std::vector<LibraryVersionInfo> versions = *core().libraries().ListLibraryVersions("fresh");
  ASSERT_EQ(versions.size(), 4u);
  EXPECT_EQ(versions.front().record.window_count, 3);
  EXPECT_EQ(versions.back().record.window_count, 6);
  EXPECT_EQ(versions.back().record.random_count, 3);
  EXPECT_EQ(versions.back().record.collective_count, 3);
}

TEST_F(GrowthTest, ShutdownInterruptsARunningJobRatherThanCancellingIt) {
  SimulatedSpheroGateway gateway(core(), [](const RunJob&, int, GatewaySession&) { return false; });
  Result<JobRecord> started = core().jobs().StartGrowth(kSphero, Request());
  ASSERT_TRUE(started.ok()) << started.status().message();
  while (gateway.runs() < 1) std::this_thread::sleep_for(1ms);
  core().Shutdown();
  const JobRecord job = *core().jobs().GetJob(started->id);
  EXPECT_EQ(job.state, "interrupted");
  EXPECT_THAT(job.message, HasSubstr("the server shut down"));
  EXPECT_EQ(Versions(), 1u);
  EXPECT_EQ(core().jobs().StartGrowth(kSphero, Request()).status().code(), Status::Code::kFailedPrecondition);
}

TEST_F(GrowthTest, AJobACrashLeftRunningIsInterruptedOnTheNextStart) {
  Result<JobRecord> orphan = store().CreateJob({"", "grow", std::string(kSphero), "{}"});
  ASSERT_TRUE(orphan.ok());
  Restart();
  const JobRecord job = *core().jobs().GetJob(orphan->id);
  EXPECT_EQ(job.state, "interrupted");
  EXPECT_EQ(job.message, kInterruptedJobMessage);
  // A watcher that has seen the final state waits out its timeout and gets it again.
  EXPECT_EQ(core().jobs().WaitForJobChange(orphan->id, job, 20ms)->updated_at_ms, job.updated_at_ms);
}

// A client that waits for a job to end and starts the next at once must find the platform free
// (issue 16: 3–4 of 10 tries were refused, the job marked finished before its worker let go).
TEST_F(GrowthTest, TheNextJobCanStartTheMomentTheLastIsSeenToEnd) {
  SimulatedSpheroGateway gateway(core(), [](const RunJob&, int, GatewaySession&) { return true; });
  GrowthRequest request = Request();
  request.max_steps = 1;
  for (int attempt = 0; attempt < 10; ++attempt) {
    request.seed = static_cast<std::uint64_t>(attempt + 1);
    Result<JobRecord> started = core().jobs().StartGrowth(kSphero, request);
    ASSERT_TRUE(started.ok()) << "attempt " << attempt << ": " << started.status().message();
    EXPECT_EQ(WaitUntilFinal(started->id).state, "succeeded") << attempt;
  }
}

}  // namespace
}  // namespace comot
