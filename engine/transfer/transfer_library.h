// TransferLibrary: one platform's transfer between robot and boid space (DESIGN §3.5) — R2B and B2R
// mappings of the 11 configuration parameters and of the temporal features on one view, the robot
// data they were built from (counts of random and collective behaviours), the source statistics id,
// mode, view, selection, class share of the source, and build metrics. Serialises to JSON that
// parses back to an identical library (doubles round-trip exactly), for storage as immutable
// versions.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/common/status.h"
#include "engine/features/feature_view.h"
#include "engine/platform/platform_description.h"
#include "engine/transfer/algorithm1.h"
#include "engine/transfer/robot_data.h"
#include "engine/transfer/source_statistics.h"

namespace comot {

// Which class share the boid source statistics are mixed at.
//  kClassBalanced: half structured, half not (default): the robot data's centre meets the boids'
//    decision boundary region rather than one class.
//  kRobotShare: the robot data's own share of collective rows (an iterative library starts with
//    none, so its first version maps onto unstructured boids only).
enum class SourceBalance { kClassBalanced, kRobotShare };
std::string_view BalanceName(SourceBalance balance);  // "class_balanced" / "robot_share"
std::optional<SourceBalance> BalanceFromName(std::string_view name);

// How the 11 configuration parameters cross between the platforms.
//  kAlgorithm1: Algorithm 1 on the robot behaviours' configurations, like the temporal features
//    (the paper). It scored best by the library-judged measure for one-shot libraries, but tuned
//    configurations it returns pin the robot (issue 12: every tuned Pioneer configuration came back
//    with Ra = Rc = 2 m, Vmax = 1) and pile robots up, judged by the ground truth. Its limit: a
//    parameter the random presets barely vary (the Sphero presets' Wa is 0–0.02) has a near-zero
//    spread, so B2R sends every tuned value back into that sliver — with random behaviours only the
//    iterative loop cannot leave the random region.
//  kBounds: each parameter mapped linearly between the platforms' bounds (the robust mapping with
//    both sides uniform over their bounds): exact inverse and never degenerate, but blind to the
//    platforms' different scales (swarm size, arena, spacing), so radii come out too small for three
//    Spheros in a 2 m arena.
//  kGrounded (default): physical similarity between the platforms (neighbour density, the distance
//    a speed unit covers per tick), then B2R's result projected onto what the robot's physics makes
//    feasible (grounded_configuration.h). Needs no robot data and the robot's physics. Measured best
//    by the ground truth on both platforms (docs/results.md).
enum class ConfigurationTransfer { kAlgorithm1, kBounds, kGrounded };
std::string_view ConfigurationTransferName(ConfigurationTransfer c);  // "algorithm1" / "bounds" / "grounded"
std::optional<ConfigurationTransfer> ConfigurationTransferFromName(std::string_view name);

struct LibraryOptions {
  TransferOptions transfer;
  ConfigurationTransfer configuration = ConfigurationTransfer::kGrounded;
  FeatureView view = FeatureView::kRecognition;
  SourceBalance balance = SourceBalance::kClassBalanced;
};

struct LibraryMetrics {
  double build_seconds = 0.0;
  int64_t robot_rows = 0;
  double mean_config_kld = 0.0;   // mean KLD(PD_S′ || PD_Tk) over R2B configuration features
  double mean_feature_kld = 0.0;  // the same over R2B temporal features
};

struct TransferLibrary {
  std::string platform;
  LibraryOptions options;
  std::string source_statistics_id;
  double source_structured_share = 0.5;
  int random_behaviours = 0;
  int collective_behaviours = 0;
  std::vector<std::string> behaviour_names;
  TransferMapping config_r2b, config_b2r;      // the 11 parameters
  TransferMapping features_r2b, features_b2r;  // the view's temporal features
  LibraryMetrics metrics;

  // R2B of a robot configuration, clamped to the boid bounds (CoMoT's search space).
  SwarmParams ConfigToBoids(const SwarmParams& robot, const PlatformDescription& boids) const;
  // B2R of a boid configuration, clamped to the robot's bounds (and, with kGrounded, made feasible).
  SwarmParams ConfigToRobot(const SwarmParams& boid, const PlatformDescription& robot) const;
  // R2B of `n` rows of the library's view, in place.
  void FeaturesToBoids(double* rows, size_t n) const;

  std::string ToJson() const;
  // Reads what ToJson writes. INVALID_ARGUMENT, naming the first bad field by its JSON path
  // ("features_r2b.features[3].source_stats.min 5 exceeds max 2"), for a malformed document and for
  // every value no library BuildLibrary makes can hold: numbers beyond float32's range, statistics
  // with min > max or negative spreads, options outside ValidateBins/ValidateSmoothing or other than
  // those each mapping is built with, KLDs that are negative or not the ones their selection picks,
  // counts that do not add up. Stored versions and imports are read by this one rule.
  static Result<TransferLibrary> FromJson(std::string_view text);
};

// Algorithm 1 in both directions on the boid statistics and the robot data: needs at least one
// behaviour with telemetry.
Result<TransferLibrary> BuildLibrary(const SourceStatistics& source, const RobotDataset& robot,
                                     const PlatformDescription& platform, const LibraryOptions& options,
                                     const PlatformDescription& boids = BoidPlatform());

}  // namespace comot
