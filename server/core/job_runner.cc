#include "server/core/job_runner.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "engine/common/rng.h"
#include "engine/platform/param_sampling.h"
#include "engine/recognition/ground_truth.h"
#include "engine/transfer/library_growth.h"
#include "server/core/growth_recorder.h"
#include "server/core/library_versions.h"
#include "server/core/stored_robot_data.h"
#include "server/core/telemetry_window.h"

namespace comot {
namespace {

constexpr std::string_view kGrowKind = "grow";
constexpr int kMaxGrowthSteps = 1000;
constexpr int kMaxInitialRandomBehaviours = 1000;

bool IsFinal(std::string_view state) {
  return state == "succeeded" || state == "failed" || state == "cancelled" || state == "interrupted";
}

bool Differs(const JobRecord& a, const JobRecord& b) {
  return a.state != b.state || a.progress != b.progress || a.message != b.message || a.result_json != b.result_json ||
         a.updated_at_ms != b.updated_at_ms;
}

std::string SpecJson(const GrowthRequest& r, int ticks) {
  return nlohmann::ordered_json{{"initial_random_behaviours", r.initial_random_behaviours},
                                {"run_seconds", r.run_seconds},
                                {"ticks_per_behaviour", ticks},
                                {"max_steps", r.max_steps},
                                {"tune_budget", r.tune_budget},
                                {"seed", r.seed},
                                {"verification", GrowthVerificationName(r.verification)},
                                {"configuration", ConfigurationTransferName(r.options.configuration)},
                                {"mode", ModeName(r.options.transfer.mode)},
                                {"selection", SelectionName(r.options.transfer.selection)},
                                {"view", ViewName(r.options.view)},
                                {"balance", BalanceName(r.options.balance)}}
      .dump();
}

std::string Seconds(double seconds) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", seconds);
  return text;
}

// Control ticks a run of `seconds` takes; one run must fit one telemetry window.
Result<int> TicksFor(double seconds, const PlatformDescription& platform) {
  if (!std::isfinite(seconds) || seconds <= 0.0)
    return Status::InvalidArgument("run_seconds must be positive and finite");
  const double ticks = std::round(seconds / platform.tick_seconds);
  if (ticks < 1) {
    return Status::InvalidArgument("run_seconds is shorter than one control tick of platform " + platform.name);
  }
  if (ticks > kMaxWindowFrames) {
    return Status::InvalidArgument("run_seconds: " + std::to_string(static_cast<long long>(ticks)) +
                                   " control ticks exceed the " + std::to_string(kMaxWindowFrames) +
                                   " frames one run may report");
  }
  return static_cast<int>(ticks);
}

// "balanced after 6 iterations; 2 rejected by the ground truth".
std::string StopMessage(const GrowthResult& grown, const GrowthSpec& spec) {
  const std::string after = " after " + std::to_string(grown.iterations) + " iterations";
  const std::string judged = spec.verification == GrowthVerification::kNone
                                 ? "; unverified (the paper's loop)"
                                 : "; " + std::to_string(grown.rejected) + " rejected by the ground truth";
  switch (grown.stop) {
    case GrowthStop::kBalanced: return "balanced" + after + judged;
    case GrowthStop::kRejections:
      return "stopped unbalanced" + after + ": the last " + std::to_string(spec.max_rejections_in_a_row) +
             " tuned behaviours failed the ground truth" + judged;
    case GrowthStop::kIterationCap: break;
  }
  return "stopped at max_steps unbalanced" + after + judged;
}

}  // namespace

struct JobRunner::GrowthPlan {
  std::string job_id;
  PlatformDescription platform;
  GrowthRequest request;
  int ticks = 0;
  StoredRobotData initial;
};

JobRunner::~JobRunner() { Shutdown(); }

Result<JobRecord> JobRunner::StartGrowth(std::string_view platform, const GrowthRequest& request) {
  Result<PlatformDescription> description = platforms_.Description(platform);
  if (!description.ok()) return description.status();
  COMOT_RETURN_IF_ERROR(ValidateLibraryOptions(request.options, artefacts_));
  Result<int> ticks = TicksFor(request.run_seconds, *description);
  if (!ticks.ok()) return ticks.status();
  if (request.max_steps < 1 || request.max_steps > kMaxGrowthSteps) {
    return Status::InvalidArgument("max_steps must be within [1, " + std::to_string(kMaxGrowthSteps) + "]");
  }
  if (request.initial_random_behaviours < 0 || request.initial_random_behaviours > kMaxInitialRandomBehaviours) {
    return Status::InvalidArgument("initial_random_behaviours must be within [0, " +
                                   std::to_string(kMaxInitialRandomBehaviours) + "]");
  }
  if (request.tune_budget < 1 || request.tune_budget > kMaxTuneBudget) {
    return Status::InvalidArgument("tune_budget must be within [1, " + std::to_string(kMaxTuneBudget) + "]");
  }
  if (request.verification == GrowthVerification::kGroundTruth) {
    Result<GroundTruth> judge = GroundTruth::For(*description);
    if (!judge.ok()) {
      return Status::FailedPrecondition("verified growth on platform " + std::string(platform) +
                                        " needs the ground truth: " + judge.status().message() +
                                        "; describe its collective criteria or ask for verification none");
    }
    const double shortest = judge->ShortestJudgedRunSeconds(description->tick_seconds);
    if (*ticks * description->tick_seconds < shortest - 1e-9) {
      return Status::InvalidArgument("run_seconds: a verified growth run on platform " + std::string(platform) +
                                     " must last at least " + Seconds(shortest) +
                                     " s (the ground truth's transient plus one judged window)");
    }
  }
  if (!gateways_.HasGateway(platform)) {
    return Status::FailedPrecondition("no gateway connected for platform " + std::string(platform));
  }
  Result<StoredRobotData> initial = LoadStoredRobotData(store_, platform, BehaviourSelection::kRandomOnly);
  if (!initial.ok()) return initial.status();
  if (initial->data.behaviours.empty() && request.initial_random_behaviours == 0) {
    return Status::FailedPrecondition(
        "platform " + std::string(platform) +
        " has no behaviour labelled random with telemetry windows to grow a library from; "
        "set initial_random_behaviours to draw some");
  }

  std::lock_guard lock(workers_mutex_);
  if (shut_down_) return Status::FailedPrecondition("the server is shutting down");
  JoinFinishedWorkersLocked();
  for (const auto& [id, worker] : workers_) {
    if (worker->platform == platform && !worker->finishing) {
      return Status::FailedPrecondition("growth job " + id + " is already running for platform " +
                                        std::string(platform));
    }
  }
  Result<JobRecord> job =
      store_.CreateJob({"", std::string(kGrowKind), std::string(platform), SpecJson(request, *ticks)});
  if (!job.ok()) return job.status();
  observer_.OnJobState(kGrowKind, "", job->state);

  auto plan =
      std::make_unique<GrowthPlan>(GrowthPlan{job->id, std::move(*description), request, *ticks, std::move(*initial)});
  auto worker = std::make_unique<Worker>();
  worker->platform = std::string(platform);
  Worker& w = *worker;
  w.thread = std::thread([this, plan = std::move(plan), &w] {
    RunGrowth(*plan, w);
    w.done = true;
  });
  workers_.emplace(job->id, std::move(worker));
  return job;
}

void JobRunner::RunGrowth(GrowthPlan& plan, Worker& worker) {
  const std::string& id = plan.job_id;
  const std::string& platform = plan.platform.name;
  const int to_draw = plan.request.initial_random_behaviours;
  JobUpdate running;
  running.state = "running";
  running.message = "growing from " + std::to_string(plan.initial.data.behaviours.size()) + " stored and " +
                    std::to_string(to_draw) + " drawn random behaviours";
  UpdateJob(id, running, "queued");

  // Robot placements and drawn behaviours: their own streams of the job's seed (GrowLibrary derives
  // tuning seeds from it).
  Rng placements = Rng::Derive(plan.request.seed, 0);
  Rng draws = Rng::Derive(plan.request.seed, 1);
  const auto cancelled = [&] { return worker.cancel.load(); };
  std::int64_t last_run_behaviour_id = 0;
  std::int64_t data_windows = plan.initial.windows;  // telemetry windows of every behaviour the loop holds
  // Runs a configuration on a gateway as a new behaviour, stored first (see the header), and counts
  // the windows the gateway filed under it.
  const auto run_as = [&](std::string_view origin, std::string_view label) -> RunNamedBehaviour {
    return [&, origin, label](const std::string& name, const SwarmParams& params, int ticks) -> Result<Trajectory> {
      if (cancelled()) return Status::Cancelled("job " + id + " was cancelled");
      Result<BehaviourRecord> stored = store_.AddBehaviour(
          {0, platform, name + "@" + id, std::string(origin), std::string(label), params, 0});
      if (!stored.ok()) return stored.status();
      last_run_behaviour_id = stored->id;
      Result<Trajectory> trajectory = gateways_.Run(
          platform, {"", id, stored->id, params, ticks, plan.platform.tick_seconds, placements.Next()}, cancelled);
      if (!trajectory.ok()) return trajectory;
      Result<BehaviourRecord> ran = store_.GetBehaviour(stored->id);  // its windows are in: the run completed
      if (!ran.ok()) return ran.status();
      data_windows += ran->window_count;
      return trajectory;
    };
  };

  Status drawn = Status::Ok();
  const RunNamedBehaviour run_sampled = run_as("sampled", "random");
  for (int k = 1; k <= to_draw && drawn.ok(); ++k) {
    JobUpdate sampling;
    sampling.message = "running drawn random behaviour " + std::to_string(k) + " of " + std::to_string(to_draw);
    UpdateJob(id, sampling);
    const std::string name = "sampled-" + std::to_string(k);
    Result<RobotBehaviour> behaviour = RecordBehaviour(
        [&](const SwarmParams& params, int ticks) { return run_sampled(name, params, ticks); }, name,
        SampleUniform(plan.platform, draws), /*collective=*/false, plan.ticks);
    drawn = behaviour.status();
    if (!behaviour.ok()) break;
    plan.initial.data.behaviours.push_back(std::move(*behaviour));
    plan.initial.behaviour_ids.push_back(last_run_behaviour_id);
  }

  GrowthJobContext context{id, plan.platform, std::min(plan.request.max_steps, plan.initial.data.random_count()), {}};
  for (size_t i = 0; i < plan.initial.behaviour_ids.size(); ++i) {
    context.behaviour_ids.emplace(plan.initial.data.behaviours[i].name, plan.initial.behaviour_ids[i]);
  }
  GrowthRecorder recorder(store_, std::move(context), observer_, [this] { NotifyJobChanged(); });
  GrowthSpec spec;
  spec.library = plan.request.options;
  spec.tuning.budget = plan.request.tune_budget;
  spec.ticks_per_behaviour = plan.ticks;
  spec.max_iterations = plan.request.max_steps;
  spec.seed = plan.request.seed;
  spec.verification = plan.request.verification;
  if (spec.verification == GrowthVerification::kNone) spec.explore_every = 0;  // the paper's loop, literally
  const TunerFactory comot = [&](uint64_t) { return std::make_unique<ComotTuner>(artefacts_.policy); };
  const Result<GrowthResult> grown =
      !drawn.ok() ? Result<GrowthResult>(drawn)
                  : GrowLibrary(artefacts_.source_statistics, plan.initial.data, plan.platform,
                                run_as("tuned", "unlabelled"), comot, artefacts_.knowledge_base, spec,
                                [&](const GrowthIteration& iteration, const RobotDataset&) -> Status {
                                  if (cancelled()) return Status::Cancelled("job " + id + " was cancelled");
                                  return recorder.Record(iteration, last_run_behaviour_id, data_windows);
                                });

  nlohmann::json result = {
      {"library_version", nullptr}, {"steps", recorder.iterations()}, {"balanced", grown.ok() && grown->balanced}};
  if (grown.ok()) {
    result["rejected"] = grown->rejected;
    result["stop"] = GrowthStopName(grown->stop);
  }
  if (recorder.last_version()) result["library_version"] = *recorder.last_version();
  if (Result<PlatformInfo> info = platforms_.GetPlatform(platform); info.ok()) {
    result["counts"] = {{"random", info->behaviours.random},
                        {"collective", info->behaviours.collective},
                        {"unlabelled", info->behaviours.unlabelled}};
  }
  const std::string after = " after " + std::to_string(recorder.iterations()) + " iterations";
  JobUpdate final_update;
  final_update.result_json = result.dump();
  if (grown.ok()) {
    final_update.state = "succeeded";
    final_update.progress = 1.0;
    final_update.message = StopMessage(*grown, spec);
  } else if (grown.status().code() == Status::Code::kCancelled && worker.interrupted) {
    final_update.state = "interrupted";
    final_update.message = "interrupted: the server shut down" + after;
  } else if (grown.status().code() == Status::Code::kCancelled) {
    final_update.state = "cancelled";
    final_update.message = "cancelled" + after;
  } else {
    final_update.state = "failed";
    final_update.message = grown.status().message();
  }
  // The platform is free before anyone can see the job ended: a client that waits for it and starts
  // the next must not find it still taken (issue 16).
  {
    std::lock_guard lock(workers_mutex_);
    worker.finishing = true;
  }
  // A failure here leaves the job "running" in the store until the next start marks it interrupted;
  // there is nobody left to report it to.
  UpdateJob(id, final_update, "running");
}

Result<JobRecord> JobRunner::CancelJob(std::string_view id) {
  Result<JobRecord> job = store_.GetJob(id);
  if (!job.ok()) return job.status();
  if (IsFinal(job->state)) {
    return Status::FailedPrecondition("job " + std::string(id) + " has already " +
                                      (job->state == "cancelled" ? "been cancelled" : job->state));
  }
  bool worker_running = false;
  {
    std::lock_guard lock(workers_mutex_);
    if (auto it = workers_.find(std::string(id)); it != workers_.end() && !it->second->done) {
      it->second->cancel = true;
      worker_running = true;
    }
  }
  // Without a worker nothing will finish the job, so it is cancelled here.
  JobUpdate update;
  update.message = worker_running ? "cancellation requested" : "cancelled";
  if (!worker_running) update.state = "cancelled";
  if (Status s = UpdateJob(job->id, update, worker_running ? "" : job->state);
      !s.ok() && s.code() != Status::Code::kFailedPrecondition) {  // the worker may have finished meanwhile
    return s;
  }
  return store_.GetJob(id);
}

Result<JobRecord> JobRunner::GetJob(std::string_view id) { return store_.GetJob(id); }

Result<std::vector<JobRecord>> JobRunner::ListJobs(std::optional<std::string_view> state) {
  return store_.ListJobs(state);
}

Result<JobRecord> JobRunner::WaitForJobChange(std::string_view id, const std::optional<JobRecord>& last_seen,
                                              std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    std::uint64_t seen = 0;
    {
      std::lock_guard lock(change_mutex_);
      seen = changes_;
    }
    Result<JobRecord> job = store_.GetJob(id);
    if (!job.ok() || !last_seen || Differs(*job, *last_seen)) return job;
    std::unique_lock lock(change_mutex_);
    if (!job_changed_.wait_until(lock, deadline, [&] { return changes_ != seen; })) return job;
  }
}

std::uint64_t JobRunner::ChangeCount() {
  std::lock_guard lock(change_mutex_);
  return changes_;
}

void JobRunner::Shutdown() {
  std::map<std::string, std::unique_ptr<Worker>> workers;
  {
    std::lock_guard lock(workers_mutex_);
    shut_down_ = true;
    for (auto& [id, worker] : workers_) {
      worker->interrupted = true;
      worker->cancel = true;
    }
    workers.swap(workers_);
  }
  for (auto& [id, worker] : workers) worker->thread.join();
}

Status JobRunner::UpdateJob(const std::string& id, const JobUpdate& update, std::string_view from_state) {
  Result<JobRecord> updated = store_.UpdateJob(id, update);
  if (updated.ok() && update.state && !from_state.empty()) observer_.OnJobState(kGrowKind, from_state, *update.state);
  NotifyJobChanged();
  return updated.status();
}

void JobRunner::NotifyJobChanged() {
  {
    std::lock_guard lock(change_mutex_);
    ++changes_;
  }
  job_changed_.notify_all();
}

void JobRunner::JoinFinishedWorkersLocked() {
  for (auto it = workers_.begin(); it != workers_.end();) {
    if (it->second->done) {
      it->second->thread.join();
      it = workers_.erase(it);
    } else {
      ++it;
    }
  }
}

}  // namespace comot
