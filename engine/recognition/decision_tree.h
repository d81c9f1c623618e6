// Decision trees for recognising structured motion: the binary tree CART grows, its weakest-link
// (cost-complexity) pruning down to a rule budget, the if-then rules a human reads and edits (with
// a JSON form that rebuilds the very same tree), and a flat classifier fast enough to label every
// agent-row of every training window, since the reward of each episode is a share of those labels.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/common/status.h"

namespace comot {

// Class 1 is structured (collective) motion; the JSON rules name the classes with these words.
inline constexpr const char* kClassNames[2] = {"unstructured", "structured"};

struct TreeNode {
  int32_t feature = -1;    // -1 for a leaf
  float threshold = 0.0f;  // a row goes left when row[feature] <= threshold
  int32_t left = -1;
  int32_t right = -1;
  double weight[2] = {0, 0};  // training weight of class 0 / class 1 reaching this node

  bool is_leaf() const { return feature < 0; }
  uint8_t label() const { return weight[1] > weight[0] ? 1 : 0; }  // majority, ties -> 0
  bool operator==(const TreeNode&) const = default;
};

class DecisionTree {
 public:
  DecisionTree() = default;
  // Node 0 is the root; every internal node's children index `nodes` and its feature is below
  // `feature_count`. The tree does not check this: it is built by TrainCart, PruneToLeaves and
  // TreeFromRules, which guarantee it.
  DecisionTree(int feature_count, std::vector<TreeNode> nodes);

  int feature_count() const { return feature_count_; }
  const std::vector<TreeNode>& nodes() const { return nodes_; }
  int LeafCount() const;  // leaves reachable from the root (0 for an empty tree)
  int Depth() const;      // edges on the longest root-to-leaf path (a lone leaf has depth 0)

  // Reference traversal; FlatClassifier is the fast path. An empty tree predicts 0.
  uint8_t Predict(const float* row) const;

 private:
  int feature_count_ = 0;
  std::vector<TreeNode> nodes_;
};

// Minimal cost-complexity pruning (Breiman et al., weakest link): repeatedly collapses the internal
// node with the smallest g(t) = (R(t) - R(T_t)) / (leaves(T_t) - 1), R the misclassified training
// weight, ties to the lowest node index, until LeafCount() <= max_leaves (values below 1 act as 1).
// A collapse removes a whole subtree, so the result may have fewer than max_leaves leaves (the
// sequence can step over the budget). The result is compacted (unreachable nodes dropped) in
// depth-first order.
DecisionTree PruneToLeaves(const DecisionTree& tree, int max_leaves);

// The whole weakest-link sequence: the full tree (alpha 0) and then one entry per collapse, with
// the g(t) of the collapsed node as alpha, so leaf counts strictly decrease down to a lone leaf.
struct PruningStep {
  double alpha;
  int leaves;
};
std::vector<PruningStep> PruningSequence(const DecisionTree& tree);

// One if-then rule per leaf: the conjunction of the conditions on the path from the root.
struct Condition {
  int32_t feature;
  bool greater;  // false: row[feature] <= threshold, true: row[feature] > threshold
  float threshold;
  bool operator==(const Condition&) const = default;
};
struct Rule {
  std::vector<Condition> conditions;
  uint8_t label;
  double support;  // training weight at the leaf
  double purity;   // majority weight / support (1 for a leaf without weight)
};

// Depth-first, left before right: the order TreeFromRules expects.
std::vector<Rule> ExtractRules(const DecisionTree& tree);

// Rebuilds the tree ExtractRules came from, node for node. Rejects rules that do not form a
// complete, consistent binary partition in that order, naming the offending rule's index.
Result<DecisionTree> TreeFromRules(int feature_count, const std::vector<Rule>& rules);

// {"feature_count": F, "features": [names], "rules": [{"if": [{"feature": "speed", "op": "<=",
//  "value": 1.25}, ...], "then": 1, "class": "structured", "support": 1234, "purity": 0.97,
//  "text": "IF speed <= 1.25 AND ... THEN structured"}, ...]}
// Values are the shortest decimals that read back as the identical float thresholds.
// feature_names must hold tree.feature_count() names (std::out_of_range otherwise).
nlohmann::json RulesToJson(const DecisionTree& tree, const std::vector<std::string>& feature_names);

// Reads RulesToJson's form (other top-level fields are ignored, so the rules can sit inside a
// larger artefact). The features must be exactly `expected_feature_names`; "class" and "text" are
// derived, "class" is checked against "then" when present and "text" is ignored. Errors name the
// rule, condition and field.
Result<DecisionTree> RulesFromJson(const nlohmann::json& json,
                                   const std::vector<std::string>& expected_feature_names);

// The fast classifier: one flat array of 16-byte nodes, laid out breadth-first so a node's right
// child is its left child + 1 and a step is `node = left + !(x <= threshold)`. Leaves loop onto
// themselves (their threshold is NaN, so the comparison always adds 1 to left = self - 1), which
// lets every row take exactly Depth() steps with no branch on the path, and lets PredictBatch walk
// several rows in lock step. Agrees with DecisionTree::Predict on every row, NaN included.
class FlatClassifier {
 public:
  FlatClassifier();  // predicts 0 for every row
  explicit FlatClassifier(const DecisionTree& tree);

  uint8_t Predict(const float* row) const;
  // rows is row-major n x stride (stride >= feature_count); writes n labels and returns how many
  // are 1.
  int64_t PredictBatch(const float* rows, int64_t n, int stride, uint8_t* labels_out) const;
  // PredictBatch without the labels.
  int64_t CountStructured(const float* rows, int64_t n, int stride) const;

 private:
  struct Node {
    float threshold;
    int32_t feature;
    int32_t left;
    uint32_t label;
  };
  template <bool kStore>
  int64_t Run(const float* rows, int64_t n, int stride, uint8_t* labels_out) const;

  std::vector<Node> nodes_;
  int depth_ = 0;
};

}  // namespace comot
