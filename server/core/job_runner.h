// JobRunner: long-running work as jobs — the JobService, and LibraryService's GrowLibrary. A growth
// job runs the engine's iterative loop (GrowLibrary, Fig. 4) on a worker thread: it starts from the
// platform's stored random behaviours with telemetry plus, when asked, random behaviours it draws
// within the bounds and runs first (origin "sampled"), tunes them through the library with CoMoT,
// runs each tuned configuration on a connected gateway (GatewayHub), and stores every iteration as
// one transaction (GrowthRecorder) until collective and random behaviours balance or the step cap.
//
// Every behaviour a gateway runs is stored before its run starts and named in the RunJob, so the
// gateway's windows — acknowledged, hence stored, as they arrive — are filed under it once. A job
// cancelled mid-run keeps that behaviour and its telemetry (acknowledged data is never dropped) but
// no library version names it.
//
// Jobs live in the store, so they survive the process: GetJob/ListJobs read it, and jobs a crash left
// running are marked "interrupted" when the store opens. Cancelling sets a flag the loop checks before
// each store and while waiting on a gateway; the job then ends "cancelled" and keeps the iterations it
// stored (each is a complete version). WaitForJobChange lets a front end stream a job's progress
// without polling. Shutdown stops running jobs the same way, but they end "interrupted", so a
// client can tell the server's stop from a user's cancel; it joins their workers.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "engine/common/status.h"
#include "engine/transfer/library_growth.h"
#include "engine/transfer/transfer_library.h"
#include "server/core/core_observer.h"
#include "server/core/gateway_hub.h"
#include "server/core/library_tuner.h"
#include "server/core/platform_catalog.h"
#include "server/core/server_artefacts.h"
#include "storage/store.h"

namespace comot {

// The defaults are the contract's (GrowLibraryRequest): a front end passes a field left 0 as the
// default here.
struct GrowthRequest {
  LibraryOptions options;                // every rebuild of the run uses them
  int initial_random_behaviours = 0;     // 0 … 1000 to draw and run before growing
  double run_seconds = 60.0;             // robot time per behaviour run
  int max_steps = 50;                    // 1 … 1000; the loop also stops when the counts balance
  int tune_budget = kDefaultTuneBudget;  // 1 … kMaxTuneBudget CoMoT steps per tuned behaviour
  std::uint64_t seed = 1;                // drawn behaviours, tuning swarms and placements derive from it
  // kGroundTruth judges each tuned behaviour on the robots and explores (engine/transfer/
  // library_growth.h); kNone is the paper's loop, which adds every tuned behaviour as collective.
  GrowthVerification verification = GrowthVerification::kGroundTruth;
};

class JobRunner {
 public:
  JobRunner(Store& store, const ServerArtefacts& artefacts, PlatformCatalog& platforms, GatewayHub& gateways,
            CoreObserver& observer)
      : store_(store), artefacts_(artefacts), platforms_(platforms), gateways_(gateways), observer_(observer) {}
  JobRunner(const JobRunner&) = delete;
  JobRunner& operator=(const JobRunner&) = delete;
  ~JobRunner();  // Shutdown()

  // Starts a growth job and returns it (queued; its worker moves it to running at once).
  // INVALID_ARGUMENT for bad request fields; FAILED_PRECONDITION when no gateway of the platform is
  // connected, a growth job of the platform is already running, there is nothing to start from
  // (no stored random behaviour with telemetry and none to draw), or verification is asked for on a
  // platform whose description has no collective criteria.
  Result<JobRecord> StartGrowth(std::string_view platform, const GrowthRequest& request);

  // Asks a running job to stop (FAILED_PRECONDITION for a finished one); returns it as it is now.
  Result<JobRecord> CancelJob(std::string_view id);
  Result<JobRecord> GetJob(std::string_view id);
  Result<std::vector<JobRecord>> ListJobs(std::optional<std::string_view> state = std::nullopt);  // oldest first

  // The job as soon as it differs from `last_seen` (at once without one), or as it is after
  // `timeout`.
  Result<JobRecord> WaitForJobChange(std::string_view id, const std::optional<JobRecord>& last_seen,
                                     std::chrono::milliseconds timeout);
  // Grows with every change of any job: a watcher that cannot block reads a job again only when it
  // has moved.
  std::uint64_t ChangeCount();

  // Stops every running job (it ends "interrupted") and waits for its worker; no job can be started
  // afterwards.
  void Shutdown();

 private:
  struct Worker {
    std::string platform;
    std::atomic<bool> cancel{false};
    std::atomic<bool> interrupted{false};  // cancelled by Shutdown, not by a client
    bool finishing = false;  // its last store is all that is left; the platform is free (workers_mutex_)
    std::atomic<bool> done{false};
    std::thread thread;
  };
  struct GrowthPlan;

  void RunGrowth(GrowthPlan& plan, Worker& worker);
  // Writes a job change and wakes watchers; `from_state` set when the state changes.
  Status UpdateJob(const std::string& id, const JobUpdate& update, std::string_view from_state = {});
  void NotifyJobChanged();
  void JoinFinishedWorkersLocked();

  Store& store_;
  const ServerArtefacts& artefacts_;
  PlatformCatalog& platforms_;
  GatewayHub& gateways_;
  CoreObserver& observer_;

  std::mutex workers_mutex_;
  std::map<std::string, std::unique_ptr<Worker>> workers_;  // by job id
  bool shut_down_ = false;

  std::mutex change_mutex_;
  std::condition_variable job_changed_;
  std::uint64_t changes_ = 0;
};

}  // namespace comot
