// Classification throughput of the knowledge base's tree (every agent-row of every window is
// classified to compute rewards) and CART training time on synthetic agent-rows.
#include <cmath>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "engine/common/rng.h"
#include "engine/recognition/cart.h"
#include "data/bundled_data.h"
#include "engine/boids/boid_simulator.h"
#include "engine/platform/presets.h"
#include "engine/recognition/decision_tree.h"
#include "engine/recognition/knowledge_base.h"

namespace comot {
namespace {

constexpr int kFeatures = 7;

struct Synthetic {
  std::vector<float> rows;
  std::vector<uint8_t> labels;
};

// Seven features of mixed scales with overlapping classes, so CART grows a large tree as it does
// on real agent-rows.
Synthetic MakeRows(int64_t n, uint64_t seed) {
  Rng rng(seed);
  Synthetic data;
  data.rows.resize(static_cast<size_t>(n) * kFeatures);
  data.labels.resize(static_cast<size_t>(n));
  for (int64_t i = 0; i < n; ++i) {
    double score = 0.0;
    for (int f = 0; f < kFeatures; ++f) {
      const double v = f % 2 == 0 ? rng.Uniform(0.0, 4.0) : rng.Normal();
      data.rows[i * kFeatures + f] = static_cast<float>(v);
      score += (f % 2 == 0 ? std::sin(1.5 * v) : v) * (f + 1) / kFeatures;
    }
    data.labels[i] = rng.Uniform() < 1.0 / (1.0 + std::exp(-2.0 * score)) ? 1 : 0;
  }
  return data;
}

const DecisionTree& KnowledgeBaseTree() {
  static const DecisionTree tree = [] {
    const Synthetic data = MakeRows(200000, 1);
    Result<DecisionTree> full =
        TrainCart(data.rows.data(), static_cast<int64_t>(data.labels.size()), kFeatures,
                  data.labels.data(), nullptr, CartOptions{});
    return PruneToLeaves(*full, 73);
  }();
  return tree;
}

const std::vector<float>& RandomRows() {
  static const std::vector<float> rows = MakeRows(1 << 20, 2).rows;
  return rows;
}

void BM_FlatPredictBatch(benchmark::State& state) {
  const FlatClassifier classifier(KnowledgeBaseTree());
  const std::vector<float>& rows = RandomRows();
  const int64_t n = static_cast<int64_t>(rows.size() / kFeatures);
  std::vector<uint8_t> labels(static_cast<size_t>(n));
  for (auto _ : state) {
    benchmark::DoNotOptimize(classifier.PredictBatch(rows.data(), n, kFeatures, labels.data()));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * n);
  state.counters["leaves"] = KnowledgeBaseTree().LeafCount();
  state.counters["depth"] = KnowledgeBaseTree().Depth();
}
BENCHMARK(BM_FlatPredictBatch);

void BM_FlatCountStructured(benchmark::State& state) {
  const FlatClassifier classifier(KnowledgeBaseTree());
  const std::vector<float>& rows = RandomRows();
  const int64_t n = static_cast<int64_t>(rows.size() / kFeatures);
  for (auto _ : state) {
    benchmark::DoNotOptimize(classifier.CountStructured(rows.data(), n, kFeatures));
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_FlatCountStructured);

// Row at a time, as KnowledgeBase::Classify does.
void BM_FlatPredictRow(benchmark::State& state) {
  const FlatClassifier classifier(KnowledgeBaseTree());
  const std::vector<float>& rows = RandomRows();
  const int64_t n = static_cast<int64_t>(rows.size() / kFeatures);
  for (auto _ : state) {
    int64_t ones = 0;
    for (int64_t i = 0; i < n; ++i) ones += classifier.Predict(rows.data() + i * kFeatures);
    benchmark::DoNotOptimize(ones);
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_FlatPredictRow);

// The pointer-chasing reference, for comparison.
void BM_TreePredict(benchmark::State& state) {
  const DecisionTree& tree = KnowledgeBaseTree();
  const std::vector<float>& rows = RandomRows();
  const int64_t n = static_cast<int64_t>(rows.size() / kFeatures);
  for (auto _ : state) {
    int64_t ones = 0;
    for (int64_t i = 0; i < n; ++i) ones += tree.Predict(rows.data() + i * kFeatures);
    benchmark::DoNotOptimize(ones);
  }
  state.SetItemsProcessed(state.iterations() * n);
}
BENCHMARK(BM_TreePredict);

// Default options (depth 24, min leaf 20, 256 bins) on range(0) rows; range(1) threads.
void BM_TrainCart(benchmark::State& state) {
  const Synthetic data = MakeRows(state.range(0), 3);
  CartOptions options;
  options.threads = static_cast<int>(state.range(1));
  int leaves = 0;
  for (auto _ : state) {
    Result<DecisionTree> tree = TrainCart(data.rows.data(), state.range(0), kFeatures,
                                          data.labels.data(), nullptr, options);
    leaves = tree->LeafCount();
    benchmark::DoNotOptimize(leaves);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.counters["leaves"] = leaves;
}
BENCHMARK(BM_TrainCart)
    ->Args({1000000, 1})
    ->Args({3200000, 1})
    ->Args({3200000, 2})
    ->Unit(benchmark::kSecond)
    ->Iterations(1);

// The reward path as CoMoT uses it: raw 12-feature rows of a real boid swarm, projected onto the
// bundled knowledge base's view and classified.
void BM_KnowledgeBaseRawRows(benchmark::State& state) {
  Result<KnowledgeBase> kb = KnowledgeBase::FromJson(embedded::KnowledgeBaseJson());
  if (!kb.ok()) {
    state.SkipWithError("no bundled knowledge base");
    return;
  }
  const SwarmParams flock =
      *ParseParamAssignments("Ws=0.2,Wa=0.6,Wc=0.05,Vmax=3,Vmin=1,Rs=20,Rc=150,Ra=150,Ps=1,Pc=1,Pa=1", {});
  BoidSimulator sim({}, flock, 1);
  std::vector<double> rows;
  for (int t = 0; t < 50; ++t) {  // a 10 000-row block: 50 frames of 200 boids
    std::vector<double> frame;
    sim.Step(&frame);
    rows.insert(rows.end(), frame.begin(), frame.end());
  }
  for (auto _ : state) benchmark::DoNotOptimize(kb->StructuredFraction(rows));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(rows.size() / kRawFeatureCount));
}
BENCHMARK(BM_KnowledgeBaseRawRows);

}  // namespace
}  // namespace comot

BENCHMARK_MAIN();
