// The one quantile every report and benchmark quotes (median rewards, p50 / p99 latencies): linear
// interpolation between the two nearest order statistics, 0 for no samples.
#pragma once

#include <algorithm>
#include <vector>

namespace comot {

inline double Quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const double position = q * static_cast<double>(values.size() - 1);
  const auto lower = static_cast<size_t>(position);
  const size_t upper = std::min(lower + 1, values.size() - 1);
  return values[lower] + (values[upper] - values[lower]) * (position - static_cast<double>(lower));
}

}  // namespace comot
