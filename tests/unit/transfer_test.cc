#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "engine/common/rng.h"
#include "engine/transfer/algorithm1.h"

namespace comot {
namespace {

using ::testing::HasSubstr;

FeatureTable Table(std::vector<std::string> names, std::vector<double> values) { return {std::move(names), std::move(values)}; }

TEST(Transfer, PaperModeIsEquationThreeExactly) {
  // Source mean 10, target mean 2: x · S̄′ / T̄k = 5x.
  const FeatureTable source = Table({"f"}, {8, 12, 10});
  const FeatureTable target = Table({"f"}, {1, 3, 2});
  Result<TransferMapping> m = BuildMapping(source, target, {TransferMode::kPaper, SimilarFeature::kSameName});
  ASSERT_TRUE(m.ok()) << m.status().message();
  EXPECT_DOUBLE_EQ(m->Apply(0, 3.0), 15.0);
  EXPECT_DOUBLE_EQ(m->Apply(0, -1.0), -5.0);  // Eq. 3 does not clamp
}

TEST(Transfer, RobustModeMapsLocationAndScaleAndClampsToTheSourceRange) {
  const FeatureTable source = Table({"f"}, {3, 7, 3, 7});   // mean 5, sd 2, range [3, 7]
  const FeatureTable target = Table({"f"}, {-1, 1, -1, 1});  // mean 0, sd 1
  Result<TransferMapping> m = BuildMapping(source, target, {TransferMode::kRobust, SimilarFeature::kSameName});
  ASSERT_TRUE(m.ok());
  EXPECT_DOUBLE_EQ(m->Apply(0, 0.5), 6.0);
  EXPECT_DOUBLE_EQ(m->Apply(0, 10.0), 7.0);
  EXPECT_DOUBLE_EQ(m->Apply(0, -10.0), 3.0);
}

TEST(Transfer, KullbackLeiblerEqualsTheHandComputedValue) {
  EXPECT_NEAR(KullbackLeibler({0.5, 0.5}, {0.25, 0.75}), 0.5 * std::log(2.0) + 0.5 * std::log(2.0 / 3.0), 1e-15);
  EXPECT_DOUBLE_EQ(KullbackLeibler({0.2, 0.8}, {0.2, 0.8}), 0.0);
}

TEST(Transfer, RebinnedHistogramsAreSmoothedProbabilitiesOnTheCommonBins) {
  // Values sit mid-way between the common edges, so no fine bin straddles one.
  Result<DistributionSet> d = Summarise(Table({"a"}, {0.5, 1.5, 1.5, 3.5}));
  ASSERT_TRUE(d.ok());
  const std::vector<double> h = Rebin(d->features[0], 1.0, 0.0, 4.0, 4, 1.0);
  double sum = 0;
  for (double p : h) sum += p;
  EXPECT_DOUBLE_EQ(sum, 1.0);
  EXPECT_NEAR(h[0], 2.0 / 8.0, 1e-12);  // (1 + 1) / (4 + 4·1)
  EXPECT_NEAR(h[1], 3.0 / 8.0, 1e-12);
  EXPECT_NEAR(h[2], 1.0 / 8.0, 1e-12);
  EXPECT_NEAR(h[3], 2.0 / 8.0, 1e-12);
}

TEST(Transfer, IdenticalDistributionsSelectTheSameNamedFeature) {
  // Three differently shaped features; the target is the source at another scale, so min_kld must
  // pair each feature with itself even though the names are not consulted.
  Rng rng(3);
  FeatureTable source{{"uniform", "normal", "skewed"}, {}}, target{{"u", "n", "s"}, {}};
  for (int r = 0; r < 5000; ++r) {
    const double u = rng.Uniform(0, 1), n = rng.Normal() + 4, s = std::exp(rng.Normal());
    source.values.insert(source.values.end(), {u, n, s});
    target.values.insert(target.values.end(), {100 * u, 100 * n, 100 * s});
  }
  Result<TransferMapping> m = BuildMapping(source, target, {TransferMode::kRobust, SimilarFeature::kMinKld});
  ASSERT_TRUE(m.ok());
  for (int k = 0; k < 3; ++k) EXPECT_EQ(m->features[k].source, k) << k;
  Result<TransferMapping> far = BuildMapping(source, target, {TransferMode::kRobust, SimilarFeature::kMaxKld});
  ASSERT_TRUE(far.ok());
  for (int k = 0; k < 3; ++k) EXPECT_NE(far->features[k].source, k) << k;
}

TEST(Transfer, ZeroMeanAndConstantFeaturesGiveNoInfOrNaN) {
  const FeatureTable source = Table({"vx", "c"}, {-2, 5, 2, 5, -1, 5, 1, 5});
  const FeatureTable target = Table({"vx", "c"}, {-1, 0, 1, 0, -3, 0, 3, 0});  // zero mean; constant zero
  for (TransferMode mode : {TransferMode::kPaper, TransferMode::kRobust}) {
    Result<TransferMapping> m = BuildMapping(source, target, {mode, SimilarFeature::kSameName});
    ASSERT_TRUE(m.ok());
    for (double x : {-3.0, 0.0, 2.5}) {
      EXPECT_TRUE(std::isfinite(m->Apply(0, x)));
      EXPECT_TRUE(std::isfinite(m->Apply(1, x)));
    }
    EXPECT_TRUE(m->features[1].degenerate);
    EXPECT_DOUBLE_EQ(m->Apply(1, 0.0), 5.0);  // a constant maps to the source mean
    for (const auto& row : m->divergences) {
      for (double d : row) EXPECT_TRUE(std::isfinite(d));
    }
  }
  // Eq. 3 cannot use a zero-mean target feature; the mapping says so rather than dividing by zero.
  EXPECT_TRUE(BuildMapping(source, target, {TransferMode::kPaper, SimilarFeature::kSameName})->features[0].degenerate);
}

// The Pioneer presets all have Vmin 0.2: its computed spread is rounding noise (4.6e-9 with twelve
// presets), which an absolute threshold took for a spread that the robust mode divided by. Eq. 3
// divides by the mean, which a constant has.
TEST(Transfer, AConstantWithRoundingNoiseInItsSpreadIsDegenerate) {
  std::vector<double> values;
  for (int r = 0; r < 12; ++r) values.insert(values.end(), {0.1 * r, 0.2});
  const FeatureTable target = Table({"v", "vmin"}, values);
  const FeatureTable source = Table({"v", "vmin"}, {0, 1, 5, 3, 10, 5});
  Result<TransferMapping> robust = BuildMapping(source, target, {TransferMode::kRobust, SimilarFeature::kSameName});
  ASSERT_TRUE(robust.ok());
  const FeatureStatistics& vmin = robust->features[1].target_stats;
  ASSERT_GT(vmin.sd, 0.0);  // the noise this test is about
  EXPECT_TRUE(robust->features[1].degenerate) << "sd " << vmin.sd;
  EXPECT_DOUBLE_EQ(robust->Apply(1, 0.3), 3.0);  // any other Vmin maps to the source mean, not to ~1e7
  EXPECT_FALSE(robust->features[0].degenerate);
  Result<TransferMapping> paper = BuildMapping(source, target, {TransferMode::kPaper, SimilarFeature::kSameName});
  ASSERT_TRUE(paper.ok());
  EXPECT_FALSE(paper->features[1].degenerate);
  EXPECT_NEAR(paper->Apply(1, 0.3), 0.3 * 3.0 / 0.2, 1e-9);
}

TEST(Transfer, RejectsMismatchedAndBadTables) {
  const FeatureTable source = Table({"a", "b"}, {1, 2, 3, 4});
  EXPECT_THAT(BuildMapping(source, Table({"a"}, {1, 2}), {}).status().message(),
              HasSubstr("same features in the same order (source has 2, target 1)"));
  EXPECT_THAT(BuildMapping(source, Table({"a", "b"}, {1, 2, 3}), {}).status().message(),
              HasSubstr("not rows x features"));
  EXPECT_THAT(BuildMapping(source, Table({"a", "b"}, {1, NAN}), {}).status().message(), HasSubstr("finite"));
  EXPECT_THAT(BuildMapping(source, Table({"a", "b"}, {}), {}).status().message(), HasSubstr("empty"));
}

}  // namespace
}  // namespace comot
