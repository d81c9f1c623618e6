// MetricsObserver: the service core's CoreObserver hooks recorded in ServerMetrics (Prometheus).
// The core reports events — a window judged, a tune, an active library changed, a job moving
// between states — and this turns them into comot_telemetry_*, comot_tune_*, comot_library_* and
// comot_jobs. Gauges that describe state rather than events (library versions, jobs by state) are
// seeded from the store once at start, then kept current by the hooks. comot_library_behaviours
// counts the behaviours of each platform's active library by label (random, collective): what tuning
// through it stands on.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "server/core/core_observer.h"
#include "server/core/service_core.h"
#include "server/metrics.h"

namespace comot::server {

class MetricsObserver final : public CoreObserver {
 public:
  explicit MetricsObserver(ServerMetrics& metrics) : metrics_(metrics) {}

  // Library version and behaviour gauges of every platform with an active library, and jobs by
  // state, as the store has them now. Call once the core has started, before serving.
  Status Seed(ServiceCore& core);

  void OnWindowIngested(WindowOutcome outcome, int frames, int robots) override;
  void OnTune(double seconds, int steps) override;
  void OnActiveLibrary(std::string_view platform, int version, int random_behaviours,
                       int collective_behaviours) override;
  void OnJobState(std::string_view kind, std::string_view from, std::string_view to) override;

 private:
  void PublishJobsLocked();

  ServerMetrics& metrics_;
  std::mutex jobs_mutex_;
  std::map<std::string, std::int64_t, std::less<>> jobs_by_state_;
};

}  // namespace comot::server
