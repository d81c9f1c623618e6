#include <set>

#include <gtest/gtest.h>

#include "engine/recognition/dataset_generator.h"
#include "tests/unit/test_params.h"

namespace comot {
namespace {

DatasetSpec SmallSpec() {
  DatasetSpec spec;
  spec.seed = 99;
  spec.target_rows = 60'000;
  spec.arena = {50, 500.0, 500.0};
  spec.max_start_tick = 200;
  spec.threads = 2;
  return spec;
}

std::set<std::array<double, kParamCount>> ConfigurationsOf(const LabelledDataset& d) {
  std::set<std::array<double, kParamCount>> out;
  for (const WindowRecord& w : d.windows) out.insert(d.configurations[w.configuration].values);
  return out;
}

TEST(DatasetGenerator, IsBalancedSplitByConfigurationAndNearTheTarget) {
  Result<GeneratedDataset> g = GenerateDataset(SmallSpec());
  ASSERT_TRUE(g.ok()) << g.status().message();
  for (const LabelledDataset* d : {&g->train, &g->test}) {
    EXPECT_GT(d->rows(), 0);
    EXPECT_EQ(d->CountLabel(0), d->CountLabel(1));
    EXPECT_EQ(static_cast<int64_t>(d->features.size()), d->rows() * kRawFeatureCount);
  }
  const int64_t total = g->train.rows() + g->test.rows();
  EXPECT_NEAR(static_cast<double>(total), 60'000.0, 4.0 * 500);  // rounding to whole windows
  EXPECT_GT(g->train.rows(), 2 * g->test.rows());
  const auto train = ConfigurationsOf(g->train);
  for (const auto& c : ConfigurationsOf(g->test)) EXPECT_EQ(train.count(c), 0u);
  EXPECT_GT(g->windows_structured + g->windows_unstructured,
            static_cast<int64_t>(g->train.windows.size() + g->test.windows.size()) - 1);
}

TEST(DatasetGenerator, SameSeedSameDataForAnyThreadCount) {
  DatasetSpec spec = SmallSpec();
  spec.target_rows = 20'000;
  Result<GeneratedDataset> a = GenerateDataset(spec);
  spec.threads = 1;
  Result<GeneratedDataset> b = GenerateDataset(spec);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a->train.features, b->train.features);
  EXPECT_EQ(a->test.features, b->test.features);
  spec.seed = 100;
  Result<GeneratedDataset> c = GenerateDataset(spec);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(a->train.features, c->train.features);
}

TEST(DatasetGenerator, WindowLabelsAreTheRatersVerdict) {
  const DatasetSpec spec = SmallSpec();
  const LabelledDataset d = SimulateConfiguration(spec, testing::School(), 5);
  ASSERT_EQ(d.windows.size(), 2u);
  for (const WindowRecord& w : d.windows) {
    EXPECT_EQ(w.label, Rater(spec.rater).Structured(w.measures) ? 1 : 0);
  }
  EXPECT_EQ(d.rows(), 2 * 10 * 50);
  ASSERT_EQ(d.agent_labels.size(), static_cast<size_t>(d.rows()));
  // Under the local rater a window is structured when on average half its agents flock.
  for (size_t w = 0; w < d.windows.size(); ++w) {
    const auto per_window = static_cast<size_t>(d.rows_per_window());
    double flocking = 0;
    for (size_t r = 0; r < per_window; ++r) flocking += d.agent_labels[w * per_window + r];
    EXPECT_NEAR(flocking / static_cast<double>(per_window), d.windows[w].measures.flocking_share, 1e-12);
  }
}

TEST(DatasetGenerator, RejectsBadSpecs) {
  DatasetSpec spec = SmallSpec();
  spec.target_rows = 0;
  EXPECT_FALSE(GenerateDataset(spec).ok());
  spec = SmallSpec();
  spec.test_share = 1.0;
  EXPECT_EQ(GenerateDataset(spec).status().message(), "test_share must be in [0, 1)");
}

}  // namespace
}  // namespace comot
