// CoreObserver: what the service core reports as it works, for a front end's metrics. The core does
// not own Prometheus (it is plain C++ over engine and storage); the server implements this interface
// with prometheus-cpp and passes it in. Every hook has an empty default, so an observer overrides only
// what it measures, and the core calls them from whichever thread did the work (request threads,
// job workers) — implementations must be thread-safe and quick. No hook carries a robot id.
#pragma once

#include <string_view>

namespace comot {

// What happened to one telemetry window.
enum class WindowOutcome { kAccepted, kDuplicate, kRejected };

class CoreObserver {
 public:
  virtual ~CoreObserver() = default;

  // A window was judged; `frames` × `robots` is its size as received (0 when unreadable).
  virtual void OnWindowIngested(WindowOutcome /*outcome*/, int /*frames*/, int /*robots*/) {}
  // A Tune call finished: wall time and tuner steps spent.
  virtual void OnTune(double /*seconds*/, int /*steps*/) {}
  // A platform's active library changed (rebuild, import, growth step or rollback), with the
  // behaviour counts of the now active version.
  virtual void OnActiveLibrary(std::string_view /*platform*/, int /*version*/, int /*random_behaviours*/,
                               int /*collective_behaviours*/) {}
  // A job moved between states; `from` is empty for a new job.
  virtual void OnJobState(std::string_view /*kind*/, std::string_view /*from*/, std::string_view /*to*/) {}
};

}  // namespace comot
