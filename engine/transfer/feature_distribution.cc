#include "engine/transfer/feature_distribution.h"

#include <algorithm>
#include <cmath>

namespace comot {
namespace {

// Moments and histogram of one feature over the rows of one class, on a given range.
struct Accumulator {
  double count = 0.0, sum = 0.0, sum_abs = 0.0, sum_squares = 0.0;
  double min = 0.0, max = 0.0;
  std::vector<double> counts;

  void Add(double v, double lo, double inv_width, int bins) {
    if (count == 0.0) min = max = v;
    min = std::min(min, v);
    max = std::max(max, v);
    count += 1.0;
    sum += v;
    sum_abs += std::fabs(v);
    sum_squares += v * v;
    const int bin = std::clamp(static_cast<int>((v - lo) * inv_width), 0, bins - 1);
    counts[static_cast<size_t>(bin)] += 1.0;
  }

  FeatureDistribution Finish(double lo, double hi) const {
    FeatureDistribution d;
    d.count = count;
    d.lo = lo;
    d.hi = hi;
    d.stats.min = min;
    d.stats.max = max;
    d.stats.mean = sum / count;
    d.stats.mean_abs = sum_abs / count;
    d.stats.sd = std::sqrt(std::max(0.0, sum_squares / count - d.stats.mean * d.stats.mean));
    d.mass = counts;
    for (double& m : d.mass) m /= count;
    return d;
  }
};

Status CheckTable(const FeatureTable& table) {
  if (table.width() == 0 || table.rows() == 0) return Status::InvalidArgument("transfer: a table is empty");
  if (table.values.size() != table.rows() * static_cast<size_t>(table.width())) {
    return Status::InvalidArgument("transfer: a table's values are not rows x features");
  }
  for (size_t i = 0; i < table.values.size(); ++i) {
    if (!std::isfinite(table.values[i])) {
      return Status::InvalidArgument("transfer: feature '" + table.names[i % table.names.size()] + "' of row " +
                                     std::to_string(i / table.names.size()) + " is not finite");
    }
  }
  return Status::Ok();
}

// Summaries of every feature of the rows whose class is `classes[row]` (one accumulator set per
// class), on each feature's range over all rows.
std::vector<DistributionSet> SummariseClasses(const FeatureTable& table, std::span<const uint8_t> labels,
                                              int class_count, int fine_bins) {
  const int width = table.width();
  const size_t rows = table.rows();
  std::vector<double> lo(static_cast<size_t>(width)), hi(static_cast<size_t>(width));
  for (int f = 0; f < width; ++f) lo[f] = hi[f] = table.at(0, f);
  for (size_t r = 0; r < rows; ++r) {
    const double* row = &table.values[r * static_cast<size_t>(width)];
    for (int f = 0; f < width; ++f) {
      lo[f] = std::min(lo[f], row[f]);
      hi[f] = std::max(hi[f], row[f]);
    }
  }
  std::vector<double> inv_width(static_cast<size_t>(width));
  for (int f = 0; f < width; ++f) inv_width[f] = hi[f] > lo[f] ? fine_bins / (hi[f] - lo[f]) : 0.0;

  std::vector<std::vector<Accumulator>> acc(static_cast<size_t>(class_count),
                                            std::vector<Accumulator>(static_cast<size_t>(width)));
  for (auto& per_class : acc) {
    for (Accumulator& a : per_class) a.counts.assign(static_cast<size_t>(fine_bins), 0.0);
  }
  for (size_t r = 0; r < rows; ++r) {
    const double* row = &table.values[r * static_cast<size_t>(width)];
    std::vector<Accumulator>& per_class = acc[labels.empty() ? 0 : labels[r]];
    for (int f = 0; f < width; ++f) per_class[f].Add(row[f], lo[f], inv_width[f], fine_bins);
  }
  std::vector<DistributionSet> sets(static_cast<size_t>(class_count));
  for (int c = 0; c < class_count; ++c) {
    sets[c].names = table.names;
    for (int f = 0; f < width; ++f) sets[c].features.push_back(acc[c][f].Finish(lo[f], hi[f]));
  }
  return sets;
}

}  // namespace

double FeatureDistribution::Cdf(double x) const {
  if (x < lo) return 0.0;
  if (x >= hi) return 1.0;
  const double position = (x - lo) / (hi - lo) * static_cast<double>(mass.size());
  const auto whole = static_cast<size_t>(position);
  double below = 0.0;
  for (size_t b = 0; b < whole; ++b) below += mass[b];
  return std::min(1.0, below + (position - static_cast<double>(whole)) * mass[whole]);
}

Result<DistributionSet> Summarise(const FeatureTable& table, int fine_bins) {
  if (Status s = CheckTable(table); !s.ok()) return s;
  if (fine_bins < 2) return Status::InvalidArgument("transfer: need at least 2 fine bins");
  return std::move(SummariseClasses(table, {}, 1, fine_bins)[0]);
}

Result<ClassDistributions> SummariseByClass(const FeatureTable& table, std::span<const uint8_t> labels,
                                            int fine_bins) {
  if (Status s = CheckTable(table); !s.ok()) return s;
  if (fine_bins < 2) return Status::InvalidArgument("transfer: need at least 2 fine bins");
  if (labels.size() != table.rows()) {
    return Status::InvalidArgument("transfer: " + std::to_string(labels.size()) + " labels for " +
                                   std::to_string(table.rows()) + " rows");
  }
  size_t structured = 0;
  for (uint8_t l : labels) {
    if (l > 1) return Status::InvalidArgument("transfer: labels must be 0 or 1");
    structured += l;
  }
  if (structured == 0 || structured == labels.size()) {
    return Status::InvalidArgument("transfer: per-class statistics need rows of both classes");
  }
  std::vector<DistributionSet> sets = SummariseClasses(table, labels, 2, fine_bins);
  return ClassDistributions{std::move(sets[1]), std::move(sets[0])};
}

DistributionSet Mix(const ClassDistributions& classes, double structured_share) {
  const double w1 = std::clamp(structured_share, 0.0, 1.0), w0 = 1.0 - w1;
  DistributionSet mixed;
  mixed.names = classes.structured.names;
  for (size_t f = 0; f < classes.structured.features.size(); ++f) {
    const FeatureDistribution& a = classes.structured.features[f];
    const FeatureDistribution& b = classes.unstructured.features[f];
    FeatureDistribution d;
    d.count = a.count + b.count;
    d.lo = a.lo;
    d.hi = a.hi;
    d.stats.mean = w1 * a.stats.mean + w0 * b.stats.mean;
    d.stats.mean_abs = w1 * a.stats.mean_abs + w0 * b.stats.mean_abs;
    const double second = w1 * (a.stats.sd * a.stats.sd + a.stats.mean * a.stats.mean) +
                          w0 * (b.stats.sd * b.stats.sd + b.stats.mean * b.stats.mean);
    d.stats.sd = std::sqrt(std::max(0.0, second - d.stats.mean * d.stats.mean));
    if (w0 == 0.0) {
      d.stats.min = a.stats.min, d.stats.max = a.stats.max;
    } else if (w1 == 0.0) {
      d.stats.min = b.stats.min, d.stats.max = b.stats.max;
    } else {
      d.stats.min = std::min(a.stats.min, b.stats.min);
      d.stats.max = std::max(a.stats.max, b.stats.max);
    }
    d.mass.resize(a.mass.size());
    for (size_t i = 0; i < a.mass.size(); ++i) d.mass[i] = w1 * a.mass[i] + w0 * b.mass[i];
    mixed.features.push_back(std::move(d));
  }
  return mixed;
}

std::vector<double> Rebin(const FeatureDistribution& distribution, double scale, double lo, double hi, int bins,
                          double smoothing) {
  std::vector<double> p(static_cast<size_t>(bins));
  const double width = hi > lo ? (hi - lo) / bins : 1.0;
  double below = 0.0;
  for (int b = 0; b < bins; ++b) {
    const double upper = b + 1 == bins ? 1.0 : distribution.Cdf((lo + (b + 1) * width) * scale);
    p[static_cast<size_t>(b)] = std::max(0.0, upper - below);
    below = std::max(below, upper);
  }
  const double total = distribution.count + smoothing * bins;
  for (double& v : p) v = (v * distribution.count + smoothing) / total;
  return p;
}

double KolmogorovSmirnov(const FeatureDistribution& a, const FeatureDistribution& b) {
  // Both CDFs are piecewise linear between their fine-bin edges, so the supremum is at an edge.
  double sup = 0.0;
  for (const FeatureDistribution* d : {&a, &b}) {
    const double n = static_cast<double>(d->mass.size());
    for (size_t e = 0; e <= d->mass.size(); ++e) {
      const double x = d->lo + (d->hi - d->lo) * static_cast<double>(e) / n;
      sup = std::max(sup, std::fabs(a.Cdf(x) - b.Cdf(x)));
      // A constant feature's CDF jumps at its value: compare just below it as well.
      const double left = std::nextafter(x, -1e300);
      sup = std::max(sup, std::fabs(a.Cdf(left) - b.Cdf(left)));
    }
  }
  return sup;
}

}  // namespace comot
