// LibraryTuner: offline tuning of a robot configuration through a platform's library (Fig. 5) — the
// TuningService's Tune. The robots' configuration goes into boid space (R2B), a tuner — CoMoT, or a
// baseline for comparison — perturbs it for at most `budget` ten-tick windows on a simulated boid swarm
// rewarded by the knowledge base, and the configuration it keeps comes back to robot space (B2R),
// within the platform's bounds. No robot runs and nothing is stored.
//
// Tune is safe to call from many threads at once: the knowledge base and the policy are read-only and
// shared, each call makes its own tuner and boid swarm, and libraries come from the shared
// LibraryCache. The same request (seed included) gives the same answer.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/status.h"
#include "engine/platform/swarm_platform.h"
#include "server/core/core_observer.h"
#include "server/core/library_cache.h"
#include "server/core/platform_catalog.h"
#include "server/core/server_artefacts.h"
#include "storage/store.h"

namespace comot {

// The paper tunes in fewer than ten steps, hence the default. A caller may spend more, up to a
// CoMoT training episode's 100 steps, beyond which the policy has never been asked to act.
inline constexpr int kDefaultTuneBudget = 10;
inline constexpr int kMaxTuneBudget = 100;

struct TuneRequest {
  std::string platform;
  SwarmParams current_params;  // robot units, within the platform's bounds
  // What the robots did under current_params, if the caller has it (same rules as a telemetry
  // window's frames). Judged through the library, its structured fraction is CoMoT's first
  // observation in place of the "nothing observed yet" a tuning otherwise starts from; the boid
  // swarm itself still starts from its own simulation of the mapped configuration.
  std::vector<TrajectoryFrame> recent_frames;
  std::optional<int> library_version;  // the active version when absent
  int budget = kDefaultTuneBudget;     // 1 … kMaxTuneBudget
  // Places the boid swarm the tuner runs on, and seeds a baseline's own draws.
  std::uint64_t seed = 1;
  std::string tuner = "comot";  // one of kTunerNames (engine/tuning/comot_policy.h)
};

struct TuneOutcome {
  std::string tuner;                 // the tuner that ran
  SwarmParams robot_params;          // the tuned configuration, robot units, within the bounds
  SwarmParams boid_params;           // the same as the tuner chose it in boid space
  SwarmParams boid_start_params;     // current_params mapped into boid space
  std::vector<double> reward_trace;  // each step's window reward 5(2f − 1)
  int steps = 0;
  int library_version = 0;
  double seconds = 0.0;  // wall time of the tuning itself
  // Share of recent_frames' agent-ticks the knowledge base calls structured, through the library:
  // what CoMoT observed first.
  std::optional<double> recent_structured_fraction;
};

// The FAILED_PRECONDITION of tuning a platform that has no active library version; it says how to get
// one.
Status NoActiveLibrary(std::string_view platform);

class LibraryTuner {
 public:
  LibraryTuner(Store& store, const ServerArtefacts& artefacts, PlatformCatalog& platforms, LibraryCache& cache,
               CoreObserver& observer)
      : store_(store), artefacts_(artefacts), platforms_(platforms), cache_(cache), observer_(observer) {}

  // NOT_FOUND for an unknown platform or library version; INVALID_ARGUMENT for parameters outside the
  // bounds, a budget outside [1, kMaxTuneBudget], an unknown tuner or bad recent frames;
  // FAILED_PRECONDITION (NoActiveLibrary) when the platform has no active library version.
  Result<TuneOutcome> Tune(const TuneRequest& request);

 private:
  Result<int> LibraryVersionFor(const TuneRequest& request);

  Store& store_;
  const ServerArtefacts& artefacts_;
  PlatformCatalog& platforms_;
  LibraryCache& cache_;
  CoreObserver& observer_;
};

}  // namespace comot
