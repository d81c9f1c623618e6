// Nearest-rank percentile of latency samples, shared by the plain-program benchmarks.
#pragma once

#include <algorithm>
#include <vector>

namespace comot::bench {

inline double Percentile(std::vector<double> samples, double q) {
  std::sort(samples.begin(), samples.end());
  return samples[static_cast<size_t>(q * static_cast<double>(samples.size() - 1))];
}

}  // namespace comot::bench
