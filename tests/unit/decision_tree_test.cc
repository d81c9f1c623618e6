#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/common/rng.h"
#include "engine/recognition/cart.h"
#include "engine/recognition/decision_tree.h"

namespace comot {
namespace {

struct Data {
  int features = 0;
  std::vector<float> rows;
  std::vector<uint8_t> labels;
  int64_t size() const { return static_cast<int64_t>(labels.size()); }
};

uint8_t BoxRule(const float* x) { return ((x[0] > 0.3f && x[1] <= 0.6f) || x[2] > 0.8f) ? 1 : 0; }

Data BoxData(int64_t n, uint64_t seed) {
  Rng rng(seed);
  Data data{3, {}, {}};
  for (int64_t i = 0; i < n; ++i) {
    float x[3];
    for (float& v : x) v = static_cast<float>(rng.Uniform());
    data.rows.insert(data.rows.end(), x, x + 3);
    data.labels.push_back(BoxRule(x));
  }
  return data;
}

// Overlapping classes on features of mixed scales, so the tree grows large as on real agent-rows.
Data NoisyData(int64_t n, int features, uint64_t seed) {
  Rng rng(seed);
  Data data{features, {}, {}};
  for (int64_t i = 0; i < n; ++i) {
    double score = 0.0;
    for (int f = 0; f < features; ++f) {
      const double v = f % 2 == 0 ? rng.Uniform(-3.0, 3.0) : 100.0 * rng.Normal();
      data.rows.push_back(static_cast<float>(v));
      score += (f % 2 == 0 ? std::sin(2.0 * v) : v / 100.0) * (f + 1) / features;
    }
    data.labels.push_back(rng.Uniform() < 1.0 / (1.0 + std::exp(-3.0 * score)) ? 1 : 0);
  }
  return data;
}

std::vector<float> RandomRows(int64_t n, int features, uint64_t seed) {
  Rng rng(seed);
  std::vector<float> rows(static_cast<size_t>(n * features));
  for (size_t i = 0; i < rows.size(); ++i) {
    rows[i] = static_cast<float>(i % 2 == 0 ? rng.Uniform(-3.5, 3.5) : 120.0 * rng.Normal());
  }
  return rows;
}

double Accuracy(const DecisionTree& tree, const Data& data) {
  int64_t right = 0;
  for (int64_t i = 0; i < data.size(); ++i) {
    right += tree.Predict(&data.rows[i * data.features]) == data.labels[i] ? 1 : 0;
  }
  return static_cast<double>(right) / static_cast<double>(data.size());
}

DecisionTree Train(const Data& data, const CartOptions& options, const float* weights = nullptr) {
  Result<DecisionTree> tree =
      TrainCart(data.rows.data(), data.size(), data.features, data.labels.data(), weights, options);
  EXPECT_TRUE(tree.ok()) << tree.status().message();
  return tree.ok() ? std::move(tree).value() : DecisionTree();
}

CartOptions ExactOptions() {
  CartOptions options;
  options.max_bins = 0;
  options.min_samples_leaf = 1;
  options.min_samples_split = 2;
  return options;
}

const std::vector<std::string>& SevenNames() {
  static const std::vector<std::string> names = {"speed", "|A|", "cos(v,A)", "|S|",
                                                 "|C|",   "nAC", "nS"};
  return names;
}

// A tree pruned to at most 73 leaves on seven features, like the knowledge base's.
const DecisionTree& SeventyThreeLeafTree() {
  static const DecisionTree tree = [] {
    CartOptions options;
    options.min_samples_leaf = 5;
    options.min_samples_split = 10;
    return PruneToLeaves(Train(NoisyData(40000, 7, 11), options), 73);
  }();
  return tree;
}

TEST(CartTest, LearnsSeparableRuleExactly) {
  const Data train = BoxData(5000, 1);
  const DecisionTree tree = Train(train, ExactOptions());
  EXPECT_EQ(Accuracy(tree, train), 1.0);
  EXPECT_GE(Accuracy(tree, BoxData(20000, 2)), 0.99);
}

// Brute-force exact CART, node by node from sorted values, as a reference for the histogram
// trainer: the same Gini proxy, tie rule (lowest feature, then lowest threshold), gain margin and
// float midpoint between the node's consecutive distinct values.
class ReferenceCart {
 public:
  ReferenceCart(const Data& data, const std::vector<float>& weights, const CartOptions& options)
      : data_(data), weights_(weights), options_(options) {}

  DecisionTree Train() {
    std::vector<int64_t> rows(static_cast<size_t>(data_.size()));
    for (size_t i = 0; i < rows.size(); ++i) rows[i] = static_cast<int64_t>(i);
    Grow(rows, 0);
    return DecisionTree(data_.features, nodes_);
  }

 private:
  static double Proxy(double w0, double w1) {
    return w0 + w1 > 0 ? (w0 * w0 + w1 * w1) / (w0 + w1) : 0.0;
  }
  static float Midpoint(float low, float high) {
    const float middle = static_cast<float>((static_cast<double>(low) + high) * 0.5);
    return middle < high ? middle : low;
  }
  float Value(int64_t row, int f) const { return data_.rows[row * data_.features + f]; }

  int32_t Grow(const std::vector<int64_t>& rows, int depth) {
    const int32_t index = static_cast<int32_t>(nodes_.size());
    nodes_.emplace_back();
    double w[2] = {0, 0};
    for (int64_t r : rows) w[data_.labels[r]] += weights_[r];
    nodes_[index].weight[0] = w[0];
    nodes_[index].weight[1] = w[1];
    const int64_t n = static_cast<int64_t>(rows.size());
    if (depth >= options_.max_depth || n < options_.min_samples_split ||
        n < 2 * options_.min_samples_leaf || w[0] <= 0 || w[1] <= 0) {
      return index;
    }
    double best = Proxy(w[0], w[1]) + 1e-12 * (w[0] + w[1]);
    int best_feature = -1;
    float best_threshold = 0.0f;
    for (int f = 0; f < data_.features; ++f) {
      std::vector<int64_t> sorted = rows;
      std::stable_sort(sorted.begin(), sorted.end(),
                       [&](int64_t a, int64_t b) { return Value(a, f) < Value(b, f); });
      double left[2] = {0, 0};
      int64_t left_rows = 0;
      for (int64_t i = 0; i < n;) {
        double group[2] = {0, 0};
        int64_t j = i;
        for (; j < n && Value(sorted[j], f) == Value(sorted[i], f); ++j) {
          group[data_.labels[sorted[j]]] += weights_[sorted[j]];
        }
        left[0] += group[0];
        left[1] += group[1];
        left_rows += j - i;
        if (j < n && left_rows >= options_.min_samples_leaf &&
            n - left_rows >= options_.min_samples_leaf) {
          const double score = Proxy(left[0], left[1]) + Proxy(w[0] - left[0], w[1] - left[1]);
          if (score > best) {
            best = score;
            best_feature = f;
            best_threshold = Midpoint(Value(sorted[i], f), Value(sorted[j], f));
          }
        }
        i = j;
      }
    }
    if (best_feature < 0) return index;
    std::vector<int64_t> left_rows, right_rows;
    for (int64_t r : rows) {
      (Value(r, best_feature) <= best_threshold ? left_rows : right_rows).push_back(r);
    }
    nodes_[index].feature = best_feature;
    nodes_[index].threshold = best_threshold;
    const int32_t left = Grow(left_rows, depth + 1);
    const int32_t right = Grow(right_rows, depth + 1);
    nodes_[index].left = left;
    nodes_[index].right = right;
    return index;
  }

  const Data& data_;
  const std::vector<float>& weights_;
  const CartOptions options_;
  std::vector<TreeNode> nodes_;
};

TEST(CartTest, ExactModeMatchesBruteForceCart) {
  Rng rng(19);
  for (const bool coarse : {true, false}) {
    // Coarse values have many ties and few distinct values; fine ones are all distinct, so small
    // nodes take the sorted-rows path.
    Data data{3, {}, {}};
    std::vector<float> weights;
    for (int i = 0; i < 600; ++i) {
      float x[3];
      for (float& v : x) {
        v = static_cast<float>(rng.Uniform(-1.0, 1.0));
        if (coarse) v = std::round(v * 20.0f) / 20.0f;
      }
      data.rows.insert(data.rows.end(), x, x + 3);
      const double p = 1.0 / (1.0 + std::exp(-4.0 * (x[0] * x[1] + std::sin(3.0f * x[2]))));
      data.labels.push_back(rng.Uniform() < p ? 1 : 0);
      weights.push_back(static_cast<float>(1 + rng.Below(3)));  // integers: sums are exact
    }
    CartOptions options = ExactOptions();
    options.min_samples_leaf = coarse ? 3 : 1;
    options.min_samples_split = coarse ? 7 : 2;
    options.max_depth = 10;
    const DecisionTree tree = Train(data, options, weights.data());
    const DecisionTree expected = ReferenceCart(data, weights, options).Train();
    EXPECT_GT(tree.LeafCount(), 30);
    EXPECT_EQ(tree.nodes(), expected.nodes()) << (coarse ? "coarse" : "fine");
  }
}

TEST(CartTest, BinnedTrainingGeneralises) {
  CartOptions options;
  options.min_samples_leaf = 1;
  options.min_samples_split = 2;
  const DecisionTree tree = Train(BoxData(20000, 3), options);
  EXPECT_GE(Accuracy(tree, BoxData(20000, 4)), 0.99);
}

TEST(CartTest, PureInputGivesOneLeaf) {
  Data data = BoxData(500, 5);
  std::fill(data.labels.begin(), data.labels.end(), 1);
  const DecisionTree tree = Train(data, ExactOptions());
  EXPECT_EQ(tree.LeafCount(), 1);
  EXPECT_EQ(tree.Depth(), 0);
  EXPECT_EQ(tree.Predict(data.rows.data()), 1);
}

TEST(CartTest, XorNeedsDepthTwo) {
  // Four stacked points with unequal counts, so the first split has a real (non-zero) gain and
  // no split inside a quadrant exists.
  Data data{2, {}, {}};
  const struct {
    float x0, x1;
    uint8_t label;
    int count;
  } quadrants[] = {{0.25f, 0.25f, 0, 100},
                   {0.75f, 0.25f, 1, 300},
                   {0.25f, 0.75f, 1, 200},
                   {0.75f, 0.75f, 0, 50}};
  for (const auto& q : quadrants) {
    for (int i = 0; i < q.count; ++i) {
      data.rows.push_back(q.x0);
      data.rows.push_back(q.x1);
      data.labels.push_back(q.label);
    }
  }
  CartOptions options = ExactOptions();
  options.max_depth = 1;
  EXPECT_LT(Accuracy(Train(data, options), data), 1.0);
  options.max_depth = 2;
  const DecisionTree tree = Train(data, options);
  EXPECT_EQ(Accuracy(tree, data), 1.0);
  EXPECT_EQ(tree.Depth(), 2);
  EXPECT_EQ(tree.LeafCount(), 4);
  EXPECT_EQ(tree.nodes()[0].threshold, 0.5f);
}

TEST(CartTest, RespectsLeafAndDepthLimits) {
  CartOptions options;
  options.max_depth = 6;
  options.min_samples_leaf = 50;
  options.min_samples_split = 120;
  const DecisionTree tree = Train(NoisyData(20000, 4, 6), options);
  EXPECT_LE(tree.Depth(), 6);
  for (const TreeNode& node : tree.nodes()) {
    const double rows = node.weight[0] + node.weight[1];
    EXPECT_GE(rows, 50);
    if (!node.is_leaf()) {
      EXPECT_GE(rows, 120);
    }
  }
}

TEST(CartTest, UniformWeightsScaleNodeWeightsOnly) {
  const Data data = NoisyData(5000, 3, 7);
  CartOptions options;
  options.min_samples_leaf = 5;
  const DecisionTree plain = Train(data, options);
  const std::vector<float> twos(data.labels.size(), 2.0f);
  const DecisionTree doubled = Train(data, options, twos.data());
  ASSERT_EQ(plain.nodes().size(), doubled.nodes().size());
  for (size_t i = 0; i < plain.nodes().size(); ++i) {
    TreeNode halved = doubled.nodes()[i];
    halved.weight[0] /= 2;
    halved.weight[1] /= 2;
    EXPECT_EQ(plain.nodes()[i], halved) << "node " << i;
  }
}

TEST(CartTest, DeterministicAndIndependentOfThreads) {
  const Data data = NoisyData(60000, 7, 8);
  std::vector<float> weights(data.labels.size());
  Rng rng(9);
  for (float& w : weights) w = static_cast<float>(rng.Uniform(0.1, 3.0));
  CartOptions options;
  options.min_samples_leaf = 10;
  for (const float* w : std::vector<const float*>{nullptr, weights.data()}) {
    const DecisionTree first = Train(data, options, w);
    const DecisionTree again = Train(data, options, w);
    options.threads = 2;
    const DecisionTree threaded = Train(data, options, w);
    options.threads = 1;
    EXPECT_GT(first.LeafCount(), 100);
    EXPECT_EQ(first.nodes(), again.nodes());
    EXPECT_EQ(first.nodes(), threaded.nodes());
  }
}

TEST(CartTest, RejectsBadInput) {
  Data data = BoxData(100, 10);
  const CartOptions options;
  auto train = [&](const Data& d, const CartOptions& o, const float* w = nullptr) {
    return TrainCart(d.rows.data(), d.size(), d.features, d.labels.data(), w, o).status();
  };
  auto expect_error = [](const Status& status, const std::string& fragment) {
    EXPECT_FALSE(status.ok());
    EXPECT_EQ(status.code(), Status::Code::kInvalidArgument);
    EXPECT_NE(status.message().find(fragment), std::string::npos) << status.message();
  };
  Data with_nan = data;
  with_nan.rows[7] = std::numeric_limits<float>::quiet_NaN();
  expect_error(train(with_nan, options), "row 2, feature 1 is not finite");
  Data with_inf = data;
  with_inf.rows[0] = std::numeric_limits<float>::infinity();
  expect_error(train(with_inf, options), "not finite");
  Data bad_label = data;
  bad_label.labels[3] = 2;
  expect_error(train(bad_label, options), "row 3 has label 2");
  expect_error(TrainCart(data.rows.data(), 0, 3, data.labels.data(), nullptr, options).status(),
               "no training rows");
  expect_error(TrainCart(data.rows.data(), 100, 0, data.labels.data(), nullptr, options).status(),
               "feature_count");
  std::vector<float> weights(100, 1.0f);
  weights[5] = -1.0f;
  expect_error(train(data, options, weights.data()), "row 5 has a weight");
  CartOptions bad = options;
  bad.max_bins = 1;
  expect_error(train(data, bad), "max_bins");
  bad = options;
  bad.min_samples_leaf = 0;
  expect_error(train(data, bad), "min_samples_leaf");
  bad = options;
  bad.min_samples_split = 1;
  expect_error(train(data, bad), "min_samples_split");
  bad = options;
  bad.max_depth = -1;
  expect_error(train(data, bad), "max_depth");
  bad = options;
  bad.threads = 0;
  expect_error(train(data, bad), "threads");
  const Data many_values = BoxData(70000, 11);
  expect_error(train(many_values, ExactOptions()), "distinct values");
}

TEST(DecisionTreeTest, ShapeOfHandBuiltTree) {
  std::vector<TreeNode> nodes(5);
  nodes[0] = {0, 1.0f, 1, 2, {3, 3}};
  nodes[1] = {-1, 0.0f, -1, -1, {2, 0}};
  nodes[2] = {1, -2.0f, 3, 4, {1, 3}};
  nodes[3] = {-1, 0.0f, -1, -1, {1, 1}};
  nodes[4] = {-1, 0.0f, -1, -1, {0, 2}};
  const DecisionTree tree(2, nodes);
  EXPECT_EQ(tree.LeafCount(), 3);
  EXPECT_EQ(tree.Depth(), 2);
  const float a[] = {1.0f, 0.0f}, b[] = {1.5f, -2.0f}, c[] = {1.5f, -1.0f};
  EXPECT_EQ(tree.Predict(a), 0);
  EXPECT_EQ(tree.Predict(b), 0);  // a tie goes to class 0
  EXPECT_EQ(tree.Predict(c), 1);
  EXPECT_EQ(DecisionTree().Predict(a), 0);
  EXPECT_EQ(DecisionTree().LeafCount(), 0);
}

class PruningTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    data_ = new Data(NoisyData(20000, 4, 12));
    CartOptions options;
    options.min_samples_leaf = 3;
    options.min_samples_split = 6;
    tree_ = new DecisionTree(Train(*data_, options));
  }
  static void TearDownTestSuite() {
    delete tree_;
    delete data_;
  }
  static Data* data_;
  static DecisionTree* tree_;
};
Data* PruningTest::data_ = nullptr;
DecisionTree* PruningTest::tree_ = nullptr;

TEST_F(PruningTest, SequenceShrinksStrictlyToOneLeaf) {
  const std::vector<PruningStep> steps = PruningSequence(*tree_);
  ASSERT_GT(tree_->LeafCount(), 500);
  ASSERT_GE(steps.size(), 2u);
  EXPECT_EQ(steps.front().leaves, tree_->LeafCount());
  EXPECT_EQ(steps.front().alpha, 0.0);
  EXPECT_EQ(steps.back().leaves, 1);
  for (size_t i = 1; i < steps.size(); ++i) {
    EXPECT_LT(steps[i].leaves, steps[i - 1].leaves);
    EXPECT_GE(steps[i].alpha, steps[i - 1].alpha - 1e-12);
  }
}

TEST_F(PruningTest, PrunedTreesAreNestedAndLoseAccuracyGradually) {
  const std::vector<PruningStep> steps = PruningSequence(*tree_);
  int previous_leaves = 0;
  double previous_accuracy = 0.0;
  for (int k : {1, 2, 3, 5, 10, 20, 50, 73, 100, 300, 1 << 30}) {
    const DecisionTree pruned = PruneToLeaves(*tree_, k);
    const int leaves = pruned.LeafCount();
    EXPECT_LE(leaves, k);
    EXPECT_GE(leaves, previous_leaves);
    EXPECT_EQ(pruned.nodes().size(), static_cast<size_t>(2 * leaves - 1)) << "not compacted";
    // The leaf count is the first of the weakest-link sequence within the budget.
    size_t s = 0;
    while (steps[s].leaves > k) ++s;
    EXPECT_EQ(leaves, steps[s].leaves);
    const double accuracy = Accuracy(pruned, *data_);
    EXPECT_GE(accuracy, previous_accuracy) << k << " leaves";
    previous_leaves = leaves;
    previous_accuracy = accuracy;
  }
  EXPECT_EQ(PruneToLeaves(*tree_, 1 << 30).nodes(), tree_->nodes());
  EXPECT_EQ(PruneToLeaves(*tree_, 0).LeafCount(), 1);
}

TEST_F(PruningTest, PruningOnlyCollapsesNodes) {
  // Every prediction of the pruned tree is the label of a node of the full tree on the row's path.
  const DecisionTree pruned = PruneToLeaves(*tree_, 40);
  const std::vector<float> rows = RandomRows(2000, 4, 13);
  for (int64_t i = 0; i < 2000; ++i) {
    const float* row = &rows[i * 4];
    int32_t full = 0;
    int32_t cut = 0;
    while (!pruned.nodes()[cut].is_leaf()) {
      const TreeNode& node = pruned.nodes()[cut];
      ASSERT_EQ(node.feature, tree_->nodes()[full].feature);
      ASSERT_EQ(node.threshold, tree_->nodes()[full].threshold);
      const bool left = row[node.feature] <= node.threshold;
      cut = left ? node.left : node.right;
      full = left ? tree_->nodes()[full].left : tree_->nodes()[full].right;
    }
    EXPECT_EQ(pruned.nodes()[cut].weight[0], tree_->nodes()[full].weight[0]);
    EXPECT_EQ(pruned.nodes()[cut].weight[1], tree_->nodes()[full].weight[1]);
  }
}

void ExpectSamePredictions(const DecisionTree& a, const DecisionTree& b, int features) {
  const std::vector<float> rows = RandomRows(100000, features, 14);
  int64_t differ = 0;
  for (int64_t i = 0; i < 100000; ++i) {
    differ += a.Predict(&rows[i * features]) != b.Predict(&rows[i * features]) ? 1 : 0;
  }
  EXPECT_EQ(differ, 0);
}

TEST(RulesTest, ExtractRulesDescribesEveryLeaf) {
  const DecisionTree& tree = SeventyThreeLeafTree();
  const std::vector<Rule> rules = ExtractRules(tree);
  ASSERT_EQ(static_cast<int>(rules.size()), tree.LeafCount());
  // A weakest-link collapse can remove several leaves at once, so the budget may be undershot.
  EXPECT_LE(rules.size(), 73u);
  EXPECT_GE(rules.size(), 60u);
  double support = 0.0;
  for (const Rule& rule : rules) {
    support += rule.support;
    EXPECT_GE(rule.purity, 0.5);
    EXPECT_LE(rule.purity, 1.0);
    EXPECT_LE(static_cast<int>(rule.conditions.size()), tree.Depth());
  }
  EXPECT_EQ(support, 40000.0);
  // The first rule is the leftmost leaf: every condition on its path is "<=".
  for (const Condition& condition : rules.front().conditions) EXPECT_FALSE(condition.greater);
  Result<DecisionTree> rebuilt = TreeFromRules(7, rules);
  ASSERT_TRUE(rebuilt.ok()) << rebuilt.status().message();
  EXPECT_EQ(rebuilt->nodes(), tree.nodes());
}

TEST(RulesTest, JsonRoundTripRebuildsTheSameTree) {
  CartOptions options;
  options.min_samples_leaf = 5;
  const DecisionTree full = Train(NoisyData(40000, 7, 11), options);
  for (const DecisionTree* tree : {&SeventyThreeLeafTree(), &full}) {
    const std::string text = RulesToJson(*tree, SevenNames()).dump(1);
    const nlohmann::json parsed = nlohmann::json::parse(text);
    Result<DecisionTree> back = RulesFromJson(parsed, SevenNames());
    ASSERT_TRUE(back.ok()) << back.status().message();
    EXPECT_EQ(back->feature_count(), 7);
    EXPECT_EQ(back->nodes(), tree->nodes());
    ExpectSamePredictions(*tree, *back, 7);
  }
}

TEST(RulesTest, JsonLooksAsDocumented) {
  std::vector<TreeNode> nodes(3);
  nodes[0] = {2, 1.25f, 1, 2, {30, 70}};
  nodes[1] = {-1, 0.0f, -1, -1, {1, 39}};
  nodes[2] = {-1, 0.0f, -1, -1, {29, 31}};
  const nlohmann::json json = RulesToJson(DecisionTree(3, nodes), {"speed", "|A|", "nS"});
  EXPECT_EQ(json["feature_count"], 3);
  EXPECT_EQ(json["features"], nlohmann::json({"speed", "|A|", "nS"}));
  const nlohmann::json& first = json["rules"][0];
  EXPECT_EQ(first["if"],
            nlohmann::json::parse(R"([{"feature": "nS", "op": "<=", "value": 1.25}])"));
  EXPECT_EQ(first["then"], 1);
  EXPECT_EQ(first["class"], "structured");
  EXPECT_EQ(first["support"], 40);
  EXPECT_TRUE(first["support"].is_number_integer());
  EXPECT_EQ(first["purity"], 39.0 / 40.0);
  EXPECT_EQ(first["text"], "IF nS <= 1.25 THEN structured");
  EXPECT_EQ(json["rules"][1]["text"], "IF nS > 1.25 THEN structured");
  const nlohmann::json lone =
      RulesToJson(DecisionTree(1, {TreeNode{-1, 0, -1, -1, {4, 1}}}), {"x"});
  EXPECT_EQ(lone["rules"][0]["text"], "IF TRUE THEN unstructured");
  EXPECT_EQ(lone["rules"][0]["if"], nlohmann::json::array());
}

TEST(RulesTest, ThresholdsRoundTripExactly) {
  const float awkward[] = {0.1f,
                           -0.3f,
                           1.0f / 3.0f,
                           std::nextafter(1.0f, 2.0f),
                           1e-30f,
                           std::numeric_limits<float>::denorm_min(),
                           std::numeric_limits<float>::max(),
                           -std::numeric_limits<float>::max(),
                           16777217.0f,
                           123456.789f,
                           0.0f};
  Rng rng(15);
  std::vector<float> thresholds(std::begin(awkward), std::end(awkward));
  while (thresholds.size() < 2047) {
    const uint32_t bits = static_cast<uint32_t>(rng.Next());
    float value;
    std::memcpy(&value, &bits, sizeof value);
    if (std::isfinite(value)) thresholds.push_back(value);
  }
  // A complete tree of depth 11 in preorder, one threshold per internal node (empty regions are
  // fine for the round trip).
  std::vector<TreeNode> nodes;
  size_t used = 0;
  auto grow = [&](auto&& self, int depth) -> int32_t {
    const int32_t at = static_cast<int32_t>(nodes.size());
    if (depth == 11) {
      nodes.push_back({-1, 0.0f, -1, -1, {static_cast<double>(at % 3), 1.0}});
      return at;
    }
    nodes.push_back({0, thresholds[used++], -1, -1, {0, 0}});
    const int32_t left = self(self, depth + 1);
    const int32_t right = self(self, depth + 1);
    nodes[at].left = left;
    nodes[at].right = right;
    for (int c = 0; c < 2; ++c) {
      nodes[at].weight[c] = nodes[left].weight[c] + nodes[right].weight[c];
    }
    return at;
  };
  grow(grow, 0);
  ASSERT_EQ(used, thresholds.size());
  const DecisionTree tree(1, nodes);
  const std::string text = RulesToJson(tree, {"x"}).dump();
  Result<DecisionTree> back = RulesFromJson(nlohmann::json::parse(text), {"x"});
  ASSERT_TRUE(back.ok()) << back.status().message();
  ASSERT_EQ(back->nodes().size(), nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i) {
    EXPECT_EQ(std::memcmp(&back->nodes()[i].threshold, &nodes[i].threshold, sizeof(float)), 0)
        << "node " << i << " threshold " << nodes[i].threshold;
  }
  EXPECT_EQ(back->nodes(), nodes);
  // Humans read the shortest decimals.
  EXPECT_NE(text.find("\"value\":0.1}"), std::string::npos);
}

class RulesFromJsonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    json_ = RulesToJson(SeventyThreeLeafTree(), SevenNames());
    ASSERT_TRUE(RulesFromJson(json_, SevenNames()).ok());
  }
  void ExpectRejected(const nlohmann::json& json, const std::vector<std::string>& fragments) {
    Result<DecisionTree> tree = RulesFromJson(json, SevenNames());
    ASSERT_FALSE(tree.ok());
    EXPECT_EQ(tree.status().code(), Status::Code::kInvalidArgument);
    for (const std::string& fragment : fragments) {
      EXPECT_NE(tree.status().message().find(fragment), std::string::npos)
          << "'" << fragment << "' not in: " << tree.status().message();
    }
  }
  // The first condition of rule 4.
  nlohmann::json& Condition4() { return json_["rules"][4]["if"][0]; }
  nlohmann::json json_;
};

TEST_F(RulesFromJsonTest, RejectsUnknownFeature) {
  Condition4()["feature"] = "velocity";
  ExpectRejected(json_, {"rules[4].if[0].feature", "unknown feature \"velocity\"", "speed"});
}

TEST_F(RulesFromJsonTest, RejectsBadOp) {
  Condition4()["op"] = "<";
  ExpectRejected(json_, {"rules[4].if[0].op", "\"<\""});
}

TEST_F(RulesFromJsonTest, RejectsNonNumberAndNonFiniteValues) {
  Condition4()["value"] = "1.5";
  ExpectRejected(json_, {"rules[4].if[0].value", "must be a number"});
  Condition4()["value"] = std::numeric_limits<double>::quiet_NaN();
  ExpectRejected(json_, {"rules[4].if[0].value", "finite"});
  Condition4()["value"] = 1e300;
  ExpectRejected(json_, {"rules[4].if[0].value", "float range"});
}

TEST_F(RulesFromJsonTest, RejectsMissingFields) {
  nlohmann::json json = json_;
  json["rules"][2].erase("support");
  ExpectRejected(json, {"rules[2]", "missing field 'support'"});
  json = json_;
  json["rules"][4]["if"][0].erase("value");
  ExpectRejected(json, {"rules[4].if[0]", "missing field 'value'"});
  json = json_;
  json["rules"][4].erase("if");
  ExpectRejected(json, {"rules[4]", "missing field 'if'"});
  json = json_;
  json.erase("rules");
  ExpectRejected(json, {"missing field 'rules'"});
  ExpectRejected(nlohmann::json::array(), {"expected an object"});
}

TEST_F(RulesFromJsonTest, RejectsBadLabelsAndNumbers) {
  nlohmann::json json = json_;
  json["rules"][1]["then"] = 2;
  ExpectRejected(json, {"rules[1].then", "must be 0 (unstructured) or 1 (structured)"});
  json = json_;
  json["rules"][1]["class"] = json["rules"][1]["then"] == 1 ? "unstructured" : "structured";
  ExpectRejected(json, {"rules[1].class"});
  json = json_;
  json["rules"][1]["purity"] = 0.2;
  ExpectRejected(json, {"rule 1", "purity"});
  json = json_;
  json["rules"][1]["support"] = "many";
  ExpectRejected(json, {"rules[1].support", "finite number"});
}

TEST_F(RulesFromJsonTest, RejectsWrongFeatureList) {
  nlohmann::json json = json_;
  json["features"][3] = "|T|";
  ExpectRejected(json, {"features[3]", "\"|T|\"", "\"|S|\""});
  json = json_;
  json["feature_count"] = 12;
  ExpectRejected(json, {"feature_count", "must be 7"});
}

TEST_F(RulesFromJsonTest, RejectsInconsistentPartitions) {
  const size_t last = json_["rules"].size() - 1;
  nlohmann::json json = json_;
  json["rules"].erase(last);
  ExpectRejected(json, {"incomplete", "no rule covers"});
  json = json_;
  json["rules"].erase(10);
  ExpectRejected(json, {"rule 10"});
  json = json_;
  std::swap(json["rules"][5], json["rules"][6]);
  ExpectRejected(json, {"rule 5"});
  json = json_;
  json["rules"].push_back(json["rules"][0]);
  ExpectRejected(json, {"rule " + std::to_string(last + 1), "extra"});
  json = json_;
  json["rules"][7]["if"][0]["value"] = json["rules"][7]["if"][0]["value"].get<double>() + 0.5;
  ExpectRejected(json, {"rule 7", "condition 0"});
  json = json_;
  json["rules"] = nlohmann::json::array();
  ExpectRejected(json, {"no rules"});
}

TEST(FlatClassifierTest, AgreesWithTree) {
  const DecisionTree& tree = SeventyThreeLeafTree();
  const FlatClassifier flat(tree);
  const int64_t n = 100003;  // not a multiple of the lane count
  const std::vector<float> rows = RandomRows(n, 7, 16);
  std::vector<uint8_t> labels(n, 7);
  int64_t expected_ones = 0;
  int64_t differ = 0;
  for (int64_t i = 0; i < n; ++i) {
    const uint8_t label = tree.Predict(&rows[i * 7]);
    expected_ones += label;
    differ += flat.Predict(&rows[i * 7]) != label ? 1 : 0;
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(expected_ones, n / 10);
  EXPECT_LT(expected_ones, n - n / 10);
  EXPECT_EQ(flat.PredictBatch(rows.data(), n, 7, labels.data()), expected_ones);
  for (int64_t i = 0; i < n; ++i) ASSERT_EQ(labels[i], tree.Predict(&rows[i * 7])) << i;
  EXPECT_EQ(flat.CountStructured(rows.data(), n, 7), expected_ones);
}

TEST(FlatClassifierTest, HandlesStrideNanAndTrivialTrees) {
  const DecisionTree& tree = SeventyThreeLeafTree();
  const FlatClassifier flat(tree);
  // Rows padded to 9 columns, a few values NaN: NaN fails "<=" and goes right in both.
  std::vector<float> rows = RandomRows(1000, 9, 17);
  Rng rng(18);
  for (int i = 0; i < 300; ++i) {
    rows[rng.Below(rows.size())] = std::numeric_limits<float>::quiet_NaN();
  }
  std::vector<uint8_t> labels(1000);
  int64_t ones = 0;
  for (int64_t i = 0; i < 1000; ++i) {
    EXPECT_EQ(flat.Predict(&rows[i * 9]), tree.Predict(&rows[i * 9]));
    ones += tree.Predict(&rows[i * 9]);
  }
  EXPECT_EQ(flat.PredictBatch(rows.data(), 1000, 9, labels.data()), ones);
  for (int64_t i = 0; i < 1000; ++i) EXPECT_EQ(labels[i], tree.Predict(&rows[i * 9]));

  EXPECT_EQ(FlatClassifier().Predict(rows.data()), 0);
  EXPECT_EQ(FlatClassifier().CountStructured(rows.data(), 1000, 9), 0);
  EXPECT_EQ(FlatClassifier(DecisionTree()).CountStructured(rows.data(), 1000, 9), 0);
  const FlatClassifier lone(DecisionTree(7, {TreeNode{-1, 0, -1, -1, {1, 2}}}));
  EXPECT_EQ(lone.CountStructured(rows.data(), 1000, 9), 1000);
}

}  // namespace
}  // namespace comot
