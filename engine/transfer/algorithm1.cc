#include "engine/transfer/algorithm1.h"

#include <algorithm>
#include <cmath>

namespace comot {

FeatureStatistics Describe(const FeatureTable& table, int feature) {
  FeatureStatistics s;
  const size_t n = table.rows();
  if (n == 0) return s;
  s.min = s.max = table.at(0, feature);
  double sum = 0.0, sum_abs = 0.0;
  for (size_t r = 0; r < n; ++r) {
    const double v = table.at(r, feature);
    sum += v;
    sum_abs += std::fabs(v);
    s.min = std::min(s.min, v);
    s.max = std::max(s.max, v);
  }
  s.mean = sum / static_cast<double>(n);
  s.mean_abs = sum_abs > 0.0 ? sum_abs / static_cast<double>(n) : 1.0;
  double squares = 0.0;
  for (size_t r = 0; r < n; ++r) squares += (table.at(r, feature) - s.mean) * (table.at(r, feature) - s.mean);
  s.sd = std::sqrt(squares / static_cast<double>(n));
  return s;
}

std::vector<double> Histogram(const FeatureTable& table, int feature, double scale, double lo, double hi,
                              int bins, double smoothing) {
  std::vector<double> counts(static_cast<size_t>(bins), smoothing);
  const double width = hi > lo ? (hi - lo) / bins : 1.0;
  for (size_t r = 0; r < table.rows(); ++r) {
    const double v = table.at(r, feature) / scale;
    const int bin = std::clamp(static_cast<int>((v - lo) / width), 0, bins - 1);
    counts[static_cast<size_t>(bin)] += 1.0;
  }
  const double total = static_cast<double>(table.rows()) + smoothing * bins;
  for (double& c : counts) c /= total;
  return counts;
}

double KullbackLeibler(const std::vector<double>& p, const std::vector<double>& q) {
  double d = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p[i] > 0.0) d += p[i] * std::log(p[i] / q[i]);
  }
  return d;
}

Result<TransferMapping> BuildMapping(const FeatureTable& source, const FeatureTable& target,
                                     const TransferOptions& options) {
  for (const FeatureTable* t : {&source, &target}) {
    if (t->width() == 0 || t->rows() == 0) return Status::InvalidArgument("transfer: a table is empty");
    if (t->values.size() != t->rows() * static_cast<size_t>(t->width())) {
      return Status::InvalidArgument("transfer: a table's values are not rows x features");
    }
    for (double v : t->values) {
      if (!std::isfinite(v)) return Status::InvalidArgument("transfer: tables must hold finite values");
    }
  }
  if (options.bins < 2 || !(options.smoothing > 0.0)) {
    return Status::InvalidArgument("transfer: need at least 2 bins and a positive smoothing");
  }
  if (options.selection == SimilarFeature::kSameName && source.names != target.names) {
    return Status::InvalidArgument("transfer: same_name selection needs the same features in the same order (source has " +
                                   std::to_string(source.width()) + ", target " + std::to_string(target.width()) + ")");
  }
  std::vector<FeatureStatistics> s_stats, t_stats;
  for (int j = 0; j < source.width(); ++j) s_stats.push_back(Describe(source, j));
  for (int k = 0; k < target.width(); ++k) t_stats.push_back(Describe(target, k));
  // Common bins over every scale-normalised value of both tables.
  double lo = 1e300, hi = -1e300;
  for (int j = 0; j < source.width(); ++j) {
    lo = std::min(lo, s_stats[j].min / s_stats[j].mean_abs);
    hi = std::max(hi, s_stats[j].max / s_stats[j].mean_abs);
  }
  for (int k = 0; k < target.width(); ++k) {
    lo = std::min(lo, t_stats[k].min / t_stats[k].mean_abs);
    hi = std::max(hi, t_stats[k].max / t_stats[k].mean_abs);
  }
  std::vector<std::vector<double>> s_hist, t_hist;
  for (int j = 0; j < source.width(); ++j) {
    s_hist.push_back(Histogram(source, j, s_stats[j].mean_abs, lo, hi, options.bins, options.smoothing));
  }
  for (int k = 0; k < target.width(); ++k) {
    t_hist.push_back(Histogram(target, k, t_stats[k].mean_abs, lo, hi, options.bins, options.smoothing));
  }

  TransferMapping mapping;
  mapping.options = options;
  for (int k = 0; k < target.width(); ++k) {
    std::vector<double> row;
    for (int j = 0; j < source.width(); ++j) row.push_back(KullbackLeibler(s_hist[j], t_hist[k]));
    int chosen = k;
    if (options.selection == SimilarFeature::kMinKld) {
      chosen = static_cast<int>(std::min_element(row.begin(), row.end()) - row.begin());
    } else if (options.selection == SimilarFeature::kMaxKld) {
      chosen = static_cast<int>(std::max_element(row.begin(), row.end()) - row.begin());
    }
    FeatureMapping f{k, chosen, row[static_cast<size_t>(chosen)], s_stats[chosen], t_stats[k], false};
    f.degenerate = options.mode == TransferMode::kPaper ? std::fabs(f.target_stats.mean) < 1e-12
                                                        : f.target_stats.sd < 1e-12;
    mapping.features.push_back(f);
    mapping.divergences.push_back(std::move(row));
  }
  return mapping;
}

double TransferMapping::Apply(int target_feature, double value) const {
  const FeatureMapping& f = features[static_cast<size_t>(target_feature)];
  if (f.degenerate) return f.source_stats.mean;
  if (options.mode == TransferMode::kPaper) return value * f.source_stats.mean / f.target_stats.mean;
  const double mapped = (value - f.target_stats.mean) * f.source_stats.sd / f.target_stats.sd + f.source_stats.mean;
  return std::clamp(mapped, f.source_stats.min, f.source_stats.max);
}

void TransferMapping::ApplyRow(double* row) const {
  for (size_t k = 0; k < features.size(); ++k) row[k] = Apply(static_cast<int>(k), row[k]);
}

}  // namespace comot
