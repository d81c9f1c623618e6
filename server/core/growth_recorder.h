// GrowthRecorder: where a growth job's engine loop (GrowLibrary) stores each iteration. The tuned
// behaviour and its telemetry are already stored (the job stores a behaviour, unlabelled, before a
// gateway runs it, and the gateway's windows as they arrive); one iteration is then one transaction —
// the tuned behaviour labelled with the loop's verdict, the rebuilt library as a new active version,
// a growth-history row naming the tuned behaviour and how it was judged, and the job's progress — so
// a crash, a cancelled job or a failed write leaves whole iterations only: every stored version is
// one the loop completed, the history never names a version that is not there, and a behaviour whose
// iteration did not complete stays unlabelled, out of every library.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "engine/common/status.h"
#include "engine/transfer/library_growth.h"
#include "server/core/core_observer.h"
#include "storage/store.h"

namespace comot {

struct GrowthJobContext {
  std::string job_id;
  PlatformDescription platform;
  int planned_iterations = 0;                         // for progress: min(max_steps, random behaviours)
  std::map<std::string, std::int64_t> behaviour_ids;  // stored id of each initial behaviour, by name
};

class GrowthRecorder {
 public:
  // `on_job_changed` runs after each stored iteration (job watchers wake on it).
  GrowthRecorder(Store& store, GrowthJobContext context, CoreObserver& observer, std::function<void()> on_job_changed)
      : store_(store), context_(std::move(context)), observer_(observer), on_job_changed_(std::move(on_job_changed)) {}

  // Stores one iteration; `tuned_behaviour_id` is the stored behaviour it added (unused for
  // iteration 0), `window_count` the telemetry windows of the data its library was built from.
  Status Record(const GrowthIteration& iteration, std::int64_t tuned_behaviour_id, std::int64_t window_count);

  std::optional<int> last_version() const { return last_version_; }
  int iterations() const { return iterations_; }  // iterations after the initial library

 private:
  Store& store_;
  const GrowthJobContext context_;
  CoreObserver& observer_;
  std::function<void()> on_job_changed_;
  std::optional<int> last_version_;
  int iterations_ = 0;
};

}  // namespace comot
