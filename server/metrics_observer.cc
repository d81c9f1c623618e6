#include "server/metrics_observer.h"

#include <algorithm>

#include "storage/records.h"

namespace comot::server {

Status MetricsObserver::Seed(ServiceCore& core) {
  Result<std::vector<PlatformInfo>> platforms = core.platforms().ListPlatforms();
  if (!platforms.ok()) return platforms.status();
  for (const PlatformInfo& platform : *platforms) {
    if (!platform.active_version) continue;
    Result<std::vector<LibraryVersionInfo>> versions = core.libraries().ListLibraryVersions(platform.description.name);
    if (!versions.ok()) return versions.status();
    for (const LibraryVersionInfo& v : *versions) {
      if (v.active) OnActiveLibrary(v.record.platform, v.record.version, v.record.random_count, v.record.collective_count);
    }
  }
  Result<std::vector<JobRecord>> jobs = core.jobs().ListJobs();
  if (!jobs.ok()) return jobs.status();
  std::lock_guard lock(jobs_mutex_);
  jobs_by_state_.clear();
  for (std::string_view state : kJobStates) jobs_by_state_[std::string(state)] = 0;
  for (const JobRecord& job : *jobs) ++jobs_by_state_[job.state];
  PublishJobsLocked();
  return Status::Ok();
}

void MetricsObserver::OnWindowIngested(WindowOutcome outcome, int frames, int /*robots*/) {
  const WindowResult result = outcome == WindowOutcome::kAccepted    ? WindowResult::kAccepted
                              : outcome == WindowOutcome::kDuplicate ? WindowResult::kDuplicate
                                                                     : WindowResult::kRejected;
  metrics_.RecordTelemetryWindow(result, static_cast<std::uint64_t>(std::max(frames, 0)));
}

void MetricsObserver::OnTune(double seconds, int steps) {
  metrics_.RecordTune(seconds, static_cast<std::uint32_t>(std::max(steps, 0)));
}

void MetricsObserver::OnActiveLibrary(std::string_view platform, int version, int random_behaviours,
                                      int collective_behaviours) {
  const std::string name(platform);
  metrics_.SetLibraryVersion(name, version);
  metrics_.SetLibraryBehaviours(name, "random", static_cast<std::uint64_t>(std::max(random_behaviours, 0)));
  metrics_.SetLibraryBehaviours(name, "collective", static_cast<std::uint64_t>(std::max(collective_behaviours, 0)));
}

void MetricsObserver::OnJobState(std::string_view /*kind*/, std::string_view from, std::string_view to) {
  std::lock_guard lock(jobs_mutex_);
  if (!from.empty()) {
    auto it = jobs_by_state_.find(from);
    if (it != jobs_by_state_.end() && it->second > 0) --it->second;
  }
  ++jobs_by_state_[std::string(to)];
  PublishJobsLocked();
}

void MetricsObserver::PublishJobsLocked() {
  for (const auto& [state, count] : jobs_by_state_) metrics_.SetJobs(state, static_cast<std::uint64_t>(count));
}

}  // namespace comot::server
