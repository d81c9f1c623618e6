// Feature distributions summarised for Algorithm 1: per feature the moments and range Eq. 3 and the
// robust mapping need, and a fine histogram from which the distribution on any common grid (the KLD
// bins) and the Kolmogorov–Smirnov distance can be read. Summaries, not rows, are what a transfer
// library is built from, so the 4 M boid rows are summarised once (SourceStatistics, shipped in
// data/) and a library build only touches the few thousand robot rows.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "engine/common/status.h"

namespace comot {

// Rows × features, row-major.
struct FeatureTable {
  std::vector<std::string> names;
  std::vector<double> values;

  int width() const { return static_cast<int>(names.size()); }
  size_t rows() const { return names.empty() ? 0 : values.size() / names.size(); }
  double at(size_t row, int feature) const { return values[row * names.size() + static_cast<size_t>(feature)]; }
};

struct FeatureStatistics {
  double mean = 0.0;
  double mean_abs = 0.0;
  double sd = 0.0;
  double min = 0.0;
  double max = 0.0;

  // What values are divided by before binning (Algorithm 1's scale normalisation); 1 for an
  // all-zero feature so it stays at zero.
  double scale() const { return mean_abs > 0.0 ? mean_abs : 1.0; }
};

// One feature: `mass` is the share of rows in each of its fine bins, equal-width over [lo, hi] (the
// range of the data it was summarised with, which for per-class summaries is shared by both classes
// so they can be mixed). Within a fine bin, mass is taken as uniform.
struct FeatureDistribution {
  double count = 0.0;  // rows summarised (the effective sample size for smoothing)
  FeatureStatistics stats;
  double lo = 0.0, hi = 0.0;
  std::vector<double> mass;

  // Share of the rows with a value ≤ x.
  double Cdf(double x) const;
};

struct DistributionSet {
  std::vector<std::string> names;
  std::vector<FeatureDistribution> features;

  int width() const { return static_cast<int>(names.size()); }
  size_t rows() const { return features.empty() ? 0 : static_cast<size_t>(features[0].count); }
};

inline constexpr int kDefaultFineBins = 256;

// Summarises every feature of the table. Rejects empty tables and non-finite values.
Result<DistributionSet> Summarise(const FeatureTable& table, int fine_bins = kDefaultFineBins);

// Per-class summaries on shared ranges, so they can be mixed in any class ratio later.
struct ClassDistributions {
  DistributionSet structured;    // label 1 (collective)
  DistributionSet unstructured;  // label 0 (random)
};
// `labels` has one 0/1 entry per row; both classes must be present.
Result<ClassDistributions> SummariseByClass(const FeatureTable& table, std::span<const uint8_t> labels,
                                            int fine_bins = kDefaultFineBins);

// The distribution of a population that is `structured_share` structured: exact mixture moments,
// histograms and range (the range over the classes given non-zero weight).
DistributionSet Mix(const ClassDistributions& classes, double structured_share);

// Probabilities on `bins` common bins over [lo, hi] of values divided by `scale`; values outside
// fall in the end bins; additive smoothing of `smoothing` pseudo-rows per bin.
std::vector<double> Rebin(const FeatureDistribution& distribution, double scale, double lo, double hi, int bins,
                          double smoothing);

// sup_x |F_a(x) − F_b(x)| on the raw values.
double KolmogorovSmirnov(const FeatureDistribution& a, const FeatureDistribution& b);

}  // namespace comot
