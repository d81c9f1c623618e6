// Algorithm 1 of the paper: per-feature distributions of source (boid) and target (robot) data,
// KL divergences between every source/target feature pair, the similar source feature S′ of each
// target feature, and the mapping of target values into the source's range — Eq. 3 (`paper` mode,
// x · S̄′ / T̄k) or a location-and-scale mapping clamped to the source range (`robust` mode, because
// Eq. 3 is unstable for zero-mean signed features such as velocity components). Works on any table
// of rows × features: configuration parameters and temporal features alike.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/status.h"
#include "engine/transfer/feature_distribution.h"

namespace comot {

enum class TransferMode { kPaper, kRobust };
// How S′ is chosen for a target feature: the source feature of the same name (robots and boids share
// the feature set), the one of minimum divergence, or of maximum divergence (the paper's literal text).
enum class SimilarFeature { kSameName, kMinKld, kMaxKld };

std::string_view ModeName(TransferMode mode);  // "paper" / "robust"
std::optional<TransferMode> ModeFromName(std::string_view name);
std::string_view SelectionName(SimilarFeature selection);  // "same_name" / "min_kld" / "max_kld"
std::optional<SimilarFeature> SelectionFromName(std::string_view name);

struct TransferOptions {
  TransferMode mode = TransferMode::kRobust;
  SimilarFeature selection = SimilarFeature::kSameName;
  int bins = 50;           // kMinBins … kMaxBins
  double smoothing = 1.0;  // additive (Laplace) pseudo-count per bin, (0, kMaxSmoothing]
};

// The options Algorithm 1 accepts, and so all a library document may hold (TransferLibrary::FromJson
// checks its options by these same rules). One bin has no shape to compare; the boid statistics keep
// 256-bin histograms (data/source_statistics.json), which common bins finer than 4096 only resample.
// The builder smooths by one pseudo-row per bin: the bound leaves six orders of magnitude above that
// and refuses what would make a probability zero or negative (smoothing ≤ 0) or every histogram
// uniform (1e308).
inline constexpr int kMinBins = 2;
inline constexpr int kMaxBins = 4096;
inline constexpr double kMaxSmoothing = 1e6;
// INVALID_ARGUMENT "<field> must be within [2, 4096], got 0".
Status ValidateBins(std::int64_t bins, std::string_view field);
// INVALID_ARGUMENT "<field> must be within (0, 1e+06], got -1".
Status ValidateSmoothing(double smoothing, std::string_view field);

// KLD(P || Q) = Σ p · log(p / q); both smoothed, so every q > 0.
double KullbackLeibler(const std::vector<double>& p, const std::vector<double>& q);

// How one target feature is mapped into the source space.
struct FeatureMapping {
  int target = 0;
  int source = 0;  // S′
  double kld = 0.0;  // KLD(PD_S′ || PD_Tk)
  FeatureStatistics source_stats, target_stats;
  // Eq. 3 cannot divide by a zero target mean, and the robust mapping cannot scale a constant
  // feature: such features map to the source mean.
  bool degenerate = false;
};

bool IsDegenerate(TransferMode mode, const FeatureStatistics& target);

struct TransferMapping {
  TransferOptions options;
  std::vector<std::string> source_names, target_names;
  std::vector<FeatureMapping> features;       // one per target feature, in target order
  std::vector<std::vector<double>> divergences;  // [target][source] KLD(PD_Sj || PD_Tk)

  double Apply(int target_feature, double value) const;
  // Maps a whole row of target features (ViewWidth values) in place.
  void ApplyRow(double* row) const;
};

// Builds the target → source mapping (R2B when target = robot, source = boids; B2R the other way).
Result<TransferMapping> BuildMapping(const DistributionSet& source, const DistributionSet& target,
                                     const TransferOptions& options);
// The same on rows (summarised first).
Result<TransferMapping> BuildMapping(const FeatureTable& source, const FeatureTable& target,
                                     const TransferOptions& options);

}  // namespace comot
