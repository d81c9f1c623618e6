// A well-behaved client beside the load: one call on a thread of its own, every `period` (back to
// back when 0), each timed; what "Tune keeps p99 ≤ 150 ms" and "/healthz answers within 50 ms" are
// read from. A failed call is counted and its first failure kept, never retried.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "engine/common/status.h"

namespace comot::reliability {

struct Latencies {
  std::vector<double> ms;  // of the calls that succeeded
  std::uint64_t failures = 0;
  std::string first_failure;

  double p50() const;
  double p99() const;
  double max() const;
  std::uint64_t calls() const { return ms.size() + failures; }
};

class LatencyProbe {
 public:
  LatencyProbe(std::function<Status()> call, std::chrono::milliseconds period);
  LatencyProbe(const LatencyProbe&) = delete;
  LatencyProbe& operator=(const LatencyProbe&) = delete;
  ~LatencyProbe();

  // What the calls measured since the previous call (or the start); the probe goes on.
  Latencies Take();

 private:
  const std::function<Status()> call_;
  const std::chrono::milliseconds period_;
  std::mutex mutex_;
  Latencies latencies_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace comot::reliability
