#include <set>

#include <gtest/gtest.h>

#include "engine/recognition/dataset_generator.h"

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
  SwarmParams p;
  p[Param::kWs] = 0.1;
  p[Param::kWa] = 0.9;
  p[Param::kWc] = 0.1;
  p[Param::kVmax] = 3;
  p[Param::kVmin] = 1;
  p[Param::kRs] = 10;
  p[Param::kRc] = 300;
  p[Param::kRa] = 300;
  p[Param::kPs] = p[Param::kPc] = p[Param::kPa] = 1;
  const LabelledDataset d = SimulateConfiguration(spec, p, 5);
  ASSERT_EQ(d.windows.size(), 2u);
  for (const WindowRecord& w : d.windows) {
    EXPECT_EQ(w.label, Rater(spec.rater).Structured(w.measures) ? 1 : 0);
  }
  EXPECT_EQ(d.rows(), 2 * 10 * 50);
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
