#include "engine/transfer/algorithm1.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace comot {

std::string_view ModeName(TransferMode mode) { return mode == TransferMode::kPaper ? "paper" : "robust"; }

std::optional<TransferMode> ModeFromName(std::string_view name) {
  if (name == "paper") return TransferMode::kPaper;
  if (name == "robust") return TransferMode::kRobust;
  return std::nullopt;
}

std::string_view SelectionName(SimilarFeature selection) {
  switch (selection) {
    case SimilarFeature::kSameName: return "same_name";
    case SimilarFeature::kMinKld: return "min_kld";
    case SimilarFeature::kMaxKld: return "max_kld";
  }
  return "same_name";
}

std::optional<SimilarFeature> SelectionFromName(std::string_view name) {
  for (SimilarFeature s : {SimilarFeature::kSameName, SimilarFeature::kMinKld, SimilarFeature::kMaxKld}) {
    if (SelectionName(s) == name) return s;
  }
  return std::nullopt;
}

Status ValidateBins(std::int64_t bins, std::string_view field) {
  if (bins >= kMinBins && bins <= kMaxBins) return Status::Ok();
  return Status::InvalidArgument(std::string(field) + " must be within [" + std::to_string(kMinBins) + ", " +
                                 std::to_string(kMaxBins) + "], got " + std::to_string(bins));
}

Status ValidateSmoothing(double smoothing, std::string_view field) {
  if (smoothing > 0.0 && smoothing <= kMaxSmoothing) return Status::Ok();
  char text[64];
  std::snprintf(text, sizeof text, " must be within (0, %g], got %g", kMaxSmoothing, smoothing);
  return Status::InvalidArgument(std::string(field) + text);
}

double KullbackLeibler(const std::vector<double>& p, const std::vector<double>& q) {
  double d = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    if (p[i] > 0.0) d += p[i] * std::log(p[i] / q[i]);
  }
  return d;
}

bool IsDegenerate(TransferMode mode, const FeatureStatistics& target) {
  // Relative, and exact where it can be: the computed spread of a constant is rounding noise of the
  // order of sqrt(ε) times its size (the Pioneer presets' Vmin 0.2 gets 4.6e-9), so an absolute
  // threshold let R2B divide by noise.
  constexpr double kRelative = 1e-6;
  if (mode == TransferMode::kPaper) return !(std::fabs(target.mean) > kRelative * target.mean_abs);
  return target.min == target.max || !(target.sd > kRelative * target.mean_abs);
}

Result<TransferMapping> BuildMapping(const DistributionSet& source, const DistributionSet& target,
                                     const TransferOptions& options) {
  if (source.width() == 0 || target.width() == 0 || source.rows() == 0 || target.rows() == 0) {
    return Status::InvalidArgument("transfer: a table is empty");
  }
  COMOT_RETURN_IF_ERROR(ValidateBins(options.bins, "transfer: bins"));
  COMOT_RETURN_IF_ERROR(ValidateSmoothing(options.smoothing, "transfer: smoothing"));
  if (options.selection == SimilarFeature::kSameName && source.names != target.names) {
    return Status::InvalidArgument("transfer: same_name selection needs the same features in the same order (source has " +
                                   std::to_string(source.width()) + ", target " + std::to_string(target.width()) + ")");
  }
  // Common bins over every scale-normalised value of both sides.
  double lo = 1e300, hi = -1e300;
  for (const DistributionSet* set : {&source, &target}) {
    for (const FeatureDistribution& d : set->features) {
      lo = std::min(lo, d.stats.min / d.stats.scale());
      hi = std::max(hi, d.stats.max / d.stats.scale());
    }
  }
  const auto histogram = [&](const FeatureDistribution& d) {
    return Rebin(d, d.stats.scale(), lo, hi, options.bins, options.smoothing);
  };
  std::vector<std::vector<double>> s_hist, t_hist;
  for (const FeatureDistribution& d : source.features) s_hist.push_back(histogram(d));
  for (const FeatureDistribution& d : target.features) t_hist.push_back(histogram(d));

  TransferMapping mapping;
  mapping.options = options;
  mapping.source_names = source.names;
  mapping.target_names = target.names;
  for (int k = 0; k < target.width(); ++k) {
    std::vector<double> row;
    for (int j = 0; j < source.width(); ++j) row.push_back(KullbackLeibler(s_hist[j], t_hist[k]));
    int chosen = k;
    if (options.selection == SimilarFeature::kMinKld) {
      chosen = static_cast<int>(std::min_element(row.begin(), row.end()) - row.begin());
    } else if (options.selection == SimilarFeature::kMaxKld) {
      chosen = static_cast<int>(std::max_element(row.begin(), row.end()) - row.begin());
    }
    FeatureMapping f{k, chosen, row[static_cast<size_t>(chosen)], source.features[chosen].stats,
                     target.features[k].stats, false};
    f.degenerate = IsDegenerate(options.mode, f.target_stats);
    mapping.features.push_back(f);
    mapping.divergences.push_back(std::move(row));
  }
  return mapping;
}

Result<TransferMapping> BuildMapping(const FeatureTable& source, const FeatureTable& target,
                                     const TransferOptions& options) {
  Result<DistributionSet> s = Summarise(source);
  if (!s.ok()) return s.status();
  Result<DistributionSet> t = Summarise(target);
  if (!t.ok()) return t.status();
  return BuildMapping(*s, *t, options);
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
