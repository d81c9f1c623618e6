#include "tests/reliability/harness/latency_probe.h"

#include <algorithm>

#include "engine/common/quantile.h"

namespace comot::reliability {

double Latencies::p50() const { return Quantile(ms, 0.5); }
double Latencies::p99() const { return Quantile(ms, 0.99); }
double Latencies::max() const { return ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end()); }

LatencyProbe::LatencyProbe(std::function<Status()> call, std::chrono::milliseconds period)
    : call_(std::move(call)), period_(period), thread_([this] {
        for (auto next = std::chrono::steady_clock::now(); !stop_; next += period_) {
          std::this_thread::sleep_until(next);
          const auto start = std::chrono::steady_clock::now();
          const Status status = call_();
          const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
          std::lock_guard lock(mutex_);
          if (status.ok()) {
            latencies_.ms.push_back(ms);
          } else if (latencies_.failures++ == 0) {
            latencies_.first_failure = status.message();
          }
          // A call longer than the period delays the next one rather than bunching them up.
          next = std::max(next, std::chrono::steady_clock::now() - period_);
        }
      }) {}

LatencyProbe::~LatencyProbe() {
  stop_ = true;
  thread_.join();
}

Latencies LatencyProbe::Take() {
  std::lock_guard lock(mutex_);
  return std::exchange(latencies_, {});
}

}  // namespace comot::reliability
