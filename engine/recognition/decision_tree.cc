#include "engine/recognition/decision_tree.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <queue>
#include <tuple>
#include <utility>

namespace comot {
namespace {

// Misclassified training weight if the node were a leaf.
double LeafError(const TreeNode& node) { return std::min(node.weight[0], node.weight[1]); }

// Nodes reachable from the root, parents before children. Iterative: a tree rebuilt from edited
// rules may be arbitrarily deep.
std::vector<int32_t> PreOrder(const std::vector<TreeNode>& nodes) {
  std::vector<int32_t> order;
  if (nodes.empty()) return order;
  std::vector<int32_t> stack = {0};
  while (!stack.empty()) {
    const int32_t at = stack.back();
    stack.pop_back();
    order.push_back(at);
    if (!nodes[at].is_leaf()) {
      stack.push_back(nodes[at].right);
      stack.push_back(nodes[at].left);
    }
  }
  return order;
}

struct Collapse {
  int32_t node;
  double alpha;
  int leaves_after;
};

// The weakest-link collapses in order, until the root is a leaf. A heap keyed by (g, node) with
// lazy invalidation keeps this O(nodes * depth * log nodes): a collapse only changes g on the path
// to the root, which a tree of 10^5 leaves could not afford to rescan in full each time.
std::vector<Collapse> WeakestLinks(const std::vector<TreeNode>& nodes) {
  const std::vector<int32_t> order = PreOrder(nodes);
  std::vector<int32_t> parent(nodes.size(), -1);
  std::vector<double> subtree_error(nodes.size(), 0.0);  // R(T_t)
  std::vector<int> leaves(nodes.size(), 0);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const TreeNode& node = nodes[*it];
    if (node.is_leaf()) {
      subtree_error[*it] = LeafError(node);
      leaves[*it] = 1;
    } else {
      subtree_error[*it] = subtree_error[node.left] + subtree_error[node.right];
      leaves[*it] = leaves[node.left] + leaves[node.right];
      parent[node.left] = *it;
      parent[node.right] = *it;
    }
  }
  // Rounding of fractional weights can leave R(t) a hair below R(T_t); collapsing then costs 0.
  auto g = [&](int32_t at) {
    return std::max(0.0, LeafError(nodes[at]) - subtree_error[at]) / (leaves[at] - 1);
  };

  using Entry = std::tuple<double, int32_t, uint32_t>;  // g, node, version
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  std::vector<uint32_t> version(nodes.size(), 0);
  std::vector<uint8_t> removed(nodes.size(), 0);  // inside an already collapsed subtree
  for (int32_t at : order) {
    if (leaves[at] > 1) heap.emplace(g(at), at, 0);
  }

  std::vector<Collapse> collapses;
  int total_leaves = order.empty() ? 0 : leaves[0];
  std::vector<int32_t> stack;
  while (!heap.empty()) {
    const auto [alpha, at, stamp] = heap.top();
    heap.pop();
    if (removed[at] || stamp != version[at]) continue;  // stale entry
    const double error_increase = LeafError(nodes[at]) - subtree_error[at];
    const int leaves_removed = leaves[at] - 1;
    stack.assign({nodes[at].left, nodes[at].right});
    while (!stack.empty()) {
      const int32_t below = stack.back();
      stack.pop_back();
      removed[below] = 1;
      if (!nodes[below].is_leaf()) {
        stack.push_back(nodes[below].left);
        stack.push_back(nodes[below].right);
      }
    }
    leaves[at] = 1;
    subtree_error[at] = LeafError(nodes[at]);
    total_leaves -= leaves_removed;
    collapses.push_back({at, alpha, total_leaves});
    for (int32_t up = parent[at]; up >= 0; up = parent[up]) {
      subtree_error[up] += error_increase;
      leaves[up] -= leaves_removed;
      heap.emplace(g(up), up, ++version[up]);
    }
  }
  return collapses;
}

// Copies the reachable part of the tree in depth-first order, turning collapsed nodes into leaves.
DecisionTree Compact(const DecisionTree& tree, const std::vector<uint8_t>& collapsed) {
  const std::vector<TreeNode>& nodes = tree.nodes();
  if (nodes.empty()) return tree;
  std::vector<TreeNode> out;
  struct Pending {
    int32_t node;
    int32_t parent;
    bool right;
  };
  std::vector<Pending> stack = {{0, -1, false}};
  while (!stack.empty()) {
    const Pending pending = stack.back();
    stack.pop_back();
    const int32_t index = static_cast<int32_t>(out.size());
    TreeNode node = nodes[pending.node];
    if (collapsed[pending.node] || node.is_leaf()) {
      node.feature = -1;
      node.threshold = 0.0f;
      node.left = -1;
      node.right = -1;
    } else {
      stack.push_back({node.right, index, true});
      stack.push_back({node.left, index, false});
    }
    out.push_back(node);
    if (pending.parent >= 0) {
      (pending.right ? out[pending.parent].right : out[pending.parent].left) = index;
    }
  }
  return DecisionTree(tree.feature_count(), std::move(out));
}

// Shortest decimal that reads back as the same float (std::to_chars guarantees the round trip).
std::string FloatText(float value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return std::string(buffer, end);
}

std::string ConditionText(const std::string& feature, const Condition& condition) {
  return feature + (condition.greater ? " > " : " <= ") + FloatText(condition.threshold);
}

std::string IndexConditionText(const Condition& condition) {
  return ConditionText("feature " + std::to_string(condition.feature), condition);
}

Status CheckRule(const Rule& rule, int feature_count, size_t index) {
  const std::string where = "rule " + std::to_string(index) + ": ";
  for (size_t c = 0; c < rule.conditions.size(); ++c) {
    const Condition& condition = rule.conditions[c];
    if (condition.feature < 0 || condition.feature >= feature_count) {
      return Status::InvalidArgument(where + "condition " + std::to_string(c) + " uses feature " +
                                     std::to_string(condition.feature) + ", outside [0, " +
                                     std::to_string(feature_count) + ")");
    }
    if (!std::isfinite(condition.threshold)) {
      return Status::InvalidArgument(where + "condition " + std::to_string(c) +
                                     " has a non-finite threshold");
    }
  }
  if (rule.label > 1) {
    return Status::InvalidArgument(where + "label must be 0 or 1, got " +
                                   std::to_string(rule.label));
  }
  if (!std::isfinite(rule.support) || rule.support < 0.0) {
    return Status::InvalidArgument(where + "support must be a finite weight >= 0, got " +
                                   std::to_string(rule.support));
  }
  if (!(rule.purity >= 0.5 && rule.purity <= 1.0)) {
    return Status::InvalidArgument(where +
                                   "purity must be in [0.5, 1] (the label is the majority "
                                   "class), got " +
                                   std::to_string(rule.purity));
  }
  return Status::Ok();
}

// Leaf weights back from support and purity. With row-count weights the majority weight is an
// integer that support * purity misses by an ulp; the integer that reproduces the recorded purity
// exactly is taken instead, so count-weighted trees come back bit for bit.
TreeNode LeafFromRule(const Rule& rule) {
  double majority = rule.support * rule.purity;
  const double whole = std::round(majority);
  if (whole != majority && whole / rule.support == rule.purity) majority = whole;
  TreeNode leaf;
  leaf.weight[rule.label] = majority;
  leaf.weight[1 - rule.label] = rule.support - majority;
  return leaf;
}

Status Invalid(const std::string& where, const std::string& what) {
  return Status::InvalidArgument(where + ": " + what);
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string joined;
  for (const std::string& name : names) joined += (joined.empty() ? "" : ", ") + name;
  return joined;
}

// A finite JSON number that fits a float, as that float.
Status ReadFloat(const nlohmann::json& value, const std::string& where, float* out) {
  if (!value.is_number()) return Invalid(where, "must be a number, got " + value.dump());
  const double number = value.get<double>();
  // Below 2^128 - 2^103 a double still rounds to a finite float (FLT_MAX itself prints as
  // 3.4028235e+38, a hair above it).
  if (!std::isfinite(number) || std::fabs(number) >= 0x1.ffffffp127) {
    return Invalid(where, "must be a finite number within float range, got " + value.dump());
  }
  *out = static_cast<float>(number);
  return Status::Ok();
}

Status ReadCondition(const nlohmann::json& json, const std::vector<std::string>& names,
                     const std::string& where, Condition* out) {
  if (!json.is_object()) return Invalid(where, "expected an object {feature, op, value}");
  for (const char* field : {"feature", "op", "value"}) {
    if (!json.contains(field)) return Invalid(where, std::string("missing field '") + field + "'");
  }
  const nlohmann::json& feature = json["feature"];
  const auto known = feature.is_string()
                         ? std::find(names.begin(), names.end(), feature.get<std::string>())
                         : names.end();
  if (known == names.end()) {
    return Invalid(where + ".feature", "unknown feature " + feature.dump() + " (expected one of " +
                                           JoinNames(names) + ")");
  }
  out->feature = static_cast<int32_t>(known - names.begin());
  const nlohmann::json& op = json["op"];
  if (op == "<=") {
    out->greater = false;
  } else if (op == ">") {
    out->greater = true;
  } else {
    return Invalid(where + ".op", "must be \"<=\" or \">\", got " + op.dump());
  }
  return ReadFloat(json["value"], where + ".value", &out->threshold);
}

Status ReadRule(const nlohmann::json& json, const std::vector<std::string>& names,
                const std::string& where, Rule* out) {
  if (!json.is_object()) return Invalid(where, "expected an object {if, then, support, purity}");
  for (const char* field : {"if", "then", "support", "purity"}) {
    if (!json.contains(field)) return Invalid(where, std::string("missing field '") + field + "'");
  }
  const nlohmann::json& conditions = json["if"];
  if (!conditions.is_array()) return Invalid(where + ".if", "must be an array of conditions");
  out->conditions.resize(conditions.size());
  for (size_t c = 0; c < conditions.size(); ++c) {
    Status status = ReadCondition(conditions[c], names, where + ".if[" + std::to_string(c) + "]",
                                  &out->conditions[c]);
    if (!status.ok()) return status;
  }
  const nlohmann::json& then = json["then"];
  if (!then.is_number_integer() || (then != 0 && then != 1)) {
    return Invalid(where + ".then",
                   "must be 0 (unstructured) or 1 (structured), got " + then.dump());
  }
  out->label = then == 1 ? 1 : 0;
  if (json.contains("class") && json["class"] != kClassNames[out->label]) {
    return Invalid(where + ".class", "is " + json["class"].dump() +
                                         " but \"then\": " + then.dump() + " means \"" +
                                         kClassNames[out->label] + "\"");
  }
  for (const char* field : {"support", "purity"}) {
    const nlohmann::json& number = json[field];
    if (!number.is_number() || !std::isfinite(number.get<double>())) {
      return Invalid(where + "." + field, "must be a finite number, got " + number.dump());
    }
  }
  out->support = json["support"].get<double>();
  out->purity = json["purity"].get<double>();
  return Status::Ok();
}

}  // namespace

DecisionTree::DecisionTree(int feature_count, std::vector<TreeNode> nodes)
    : feature_count_(feature_count), nodes_(std::move(nodes)) {}

int DecisionTree::LeafCount() const {
  int leaves = 0;
  for (int32_t at : PreOrder(nodes_)) leaves += nodes_[at].is_leaf() ? 1 : 0;
  return leaves;
}

int DecisionTree::Depth() const {
  if (nodes_.empty()) return 0;
  int depth = 0;
  std::vector<std::pair<int32_t, int>> stack = {{0, 0}};
  while (!stack.empty()) {
    const auto [at, level] = stack.back();
    stack.pop_back();
    depth = std::max(depth, level);
    if (!nodes_[at].is_leaf()) {
      stack.emplace_back(nodes_[at].left, level + 1);
      stack.emplace_back(nodes_[at].right, level + 1);
    }
  }
  return depth;
}

uint8_t DecisionTree::Predict(const float* row) const {
  if (nodes_.empty()) return 0;
  int32_t at = 0;
  while (!nodes_[at].is_leaf()) {
    const TreeNode& node = nodes_[at];
    at = row[node.feature] <= node.threshold ? node.left : node.right;
  }
  return nodes_[at].label();
}

DecisionTree PruneToLeaves(const DecisionTree& tree, int max_leaves) {
  const int target = std::max(1, max_leaves);
  std::vector<uint8_t> collapsed(tree.nodes().size(), 0);
  if (tree.LeafCount() > target) {
    for (const Collapse& collapse : WeakestLinks(tree.nodes())) {
      collapsed[collapse.node] = 1;
      if (collapse.leaves_after <= target) break;
    }
  }
  return Compact(tree, collapsed);
}

std::vector<PruningStep> PruningSequence(const DecisionTree& tree) {
  std::vector<PruningStep> steps;
  if (tree.nodes().empty()) return steps;
  steps.push_back({0.0, tree.LeafCount()});
  for (const Collapse& collapse : WeakestLinks(tree.nodes())) {
    steps.push_back({collapse.alpha, collapse.leaves_after});
  }
  return steps;
}

std::vector<Rule> ExtractRules(const DecisionTree& tree) {
  const std::vector<TreeNode>& nodes = tree.nodes();
  std::vector<Rule> rules;
  if (nodes.empty()) return rules;
  struct Pending {
    int32_t node;
    size_t path_length;  // conditions above the node's parent's branch
    Condition branch;    // the condition leading into the node (unused at the root)
  };
  std::vector<Condition> path;
  std::vector<Pending> stack = {{0, 0, {}}};
  while (!stack.empty()) {
    const Pending pending = stack.back();
    stack.pop_back();
    path.resize(pending.path_length);
    if (pending.node != 0) path.push_back(pending.branch);
    const TreeNode& node = nodes[pending.node];
    if (node.is_leaf()) {
      const double support = node.weight[0] + node.weight[1];
      const double majority = node.weight[node.label()];
      rules.push_back({path, node.label(), support, support > 0.0 ? majority / support : 1.0});
    } else {
      stack.push_back({node.right, path.size(), {node.feature, true, node.threshold}});
      stack.push_back({node.left, path.size(), {node.feature, false, node.threshold}});
    }
  }
  return rules;
}

Result<DecisionTree> TreeFromRules(int feature_count, const std::vector<Rule>& rules) {
  if (feature_count <= 0) {
    return Status::InvalidArgument("feature_count must be positive, got " +
                                   std::to_string(feature_count));
  }
  if (rules.empty()) return Status::InvalidArgument("no rules: a tree has at least one leaf");
  for (size_t r = 0; r < rules.size(); ++r) {
    Status status = CheckRule(rules[r], feature_count, r);
    if (!status.ok()) return status;
  }

  // Rules arrive in depth-first order, so the tree grows along one open path: each rule must
  // repeat that path's conditions and then either end (a leaf) or open a "<=" branch deeper.
  struct Open {
    int32_t node;
    bool right;  // filling the "> threshold" side
  };
  std::vector<Open> path;
  std::vector<TreeNode> nodes;
  size_t next = 0;
  size_t prefix_checked = rules.size();
  while (true) {
    if (next == rules.size()) {
      std::string region;
      for (const Open& open : path) {
        const TreeNode& node = nodes[open.node];
        region += (region.empty() ? "" : " AND ") +
                  IndexConditionText({node.feature, open.right, node.threshold});
      }
      return Status::InvalidArgument("rules end at rule " + std::to_string(next - 1) +
                                     " but the partition is incomplete: no rule covers " + region);
    }
    const Rule& rule = rules[next];
    const std::string where = "rule " + std::to_string(next) + ": ";
    const size_t depth = path.size();
    // A rule is met again after each branch it opens; those conditions are its own, so only its
    // first visit needs the prefix check.
    const size_t checked = next == prefix_checked ? depth : 0;
    prefix_checked = next;
    if (rule.conditions.size() < depth) {
      return Status::InvalidArgument(where + "has " + std::to_string(rule.conditions.size()) +
                                     " conditions, but the region it must cover lies at depth " +
                                     std::to_string(depth));
    }
    for (size_t c = checked; c < depth; ++c) {
      const TreeNode& node = nodes[path[c].node];
      const Condition expected{node.feature, path[c].right, node.threshold};
      if (!(rule.conditions[c] == expected)) {
        return Status::InvalidArgument(
            where + "condition " + std::to_string(c) + " is \"" +
            IndexConditionText(rule.conditions[c]) + "\" but the partition needs \"" +
            IndexConditionText(expected) + "\" here (a rule is missing, extra or out of order)");
      }
    }
    const int32_t index = static_cast<int32_t>(nodes.size());
    nodes.emplace_back();
    if (!path.empty()) {
      TreeNode& parent = nodes[path.back().node];
      (path.back().right ? parent.right : parent.left) = index;
    }
    if (rule.conditions.size() == depth) {
      nodes[index] = LeafFromRule(rule);
      if (nodes[index].label() != rule.label) {
        return Status::InvalidArgument(where + "label " + std::to_string(rule.label) +
                                       " is not the majority class at purity " +
                                       std::to_string(rule.purity) + " (ties go to class 0)");
      }
      ++next;
      while (!path.empty() && path.back().right) path.pop_back();
      if (path.empty()) break;
      path.back().right = true;
    } else {
      const Condition& split = rule.conditions[depth];
      if (split.greater) {
        return Status::InvalidArgument(
            where + "condition " + std::to_string(depth) + " \"" + IndexConditionText(split) +
            "\" comes before any rule for its \"<=\" side (rules are depth-first, left first)");
      }
      nodes[index].feature = split.feature;
      nodes[index].threshold = split.threshold;
      path.push_back({index, false});
    }
  }
  if (next != rules.size()) {
    return Status::InvalidArgument("rule " + std::to_string(next) +
                                   ": the rules before it already cover every row (it is extra "
                                   "or out of order)");
  }
  // Preorder puts children after parents, so one backward pass sums the leaves' weights upward.
  for (size_t i = nodes.size(); i-- > 0;) {
    TreeNode& node = nodes[i];
    if (node.is_leaf()) continue;
    for (int c = 0; c < 2; ++c) {
      node.weight[c] = nodes[node.left].weight[c] + nodes[node.right].weight[c];
    }
  }
  return DecisionTree(feature_count, std::move(nodes));
}

nlohmann::json RulesToJson(const DecisionTree& tree,
                           const std::vector<std::string>& feature_names) {
  nlohmann::json features = nlohmann::json::array();
  for (int f = 0; f < tree.feature_count(); ++f) features.push_back(feature_names.at(f));
  nlohmann::json rules = nlohmann::json::array();
  for (const Rule& rule : ExtractRules(tree)) {
    nlohmann::json conditions = nlohmann::json::array();
    std::string text;
    for (const Condition& condition : rule.conditions) {
      const std::string& name = feature_names.at(condition.feature);
      // The double nearest the shortest decimal prints as that decimal; the float it reads back
      // as is checked, falling back to the float's exact value if double rounding ever bit.
      const std::string decimal = FloatText(condition.threshold);
      double value = 0.0;
      std::from_chars(decimal.data(), decimal.data() + decimal.size(), value);
      if (static_cast<float>(value) != condition.threshold) value = condition.threshold;
      conditions.push_back(
          {{"feature", name}, {"op", condition.greater ? ">" : "<="}, {"value", value}});
      text += (text.empty() ? "IF " : " AND ") + ConditionText(name, condition);
    }
    if (text.empty()) text = "IF TRUE";
    nlohmann::json support = rule.support;
    if (rule.support == std::floor(rule.support) && rule.support < 0x1p53) {
      support = static_cast<int64_t>(rule.support);  // row counts read as integers
    }
    rules.push_back({{"if", std::move(conditions)},
                     {"then", rule.label},
                     {"class", kClassNames[rule.label]},
                     {"support", std::move(support)},
                     {"purity", rule.purity},
                     {"text", text + " THEN " + kClassNames[rule.label]}});
  }
  return {{"feature_count", tree.feature_count()},
          {"features", std::move(features)},
          {"rules", std::move(rules)}};
}

Result<DecisionTree> RulesFromJson(const nlohmann::json& json,
                                   const std::vector<std::string>& expected_feature_names) {
  const std::vector<std::string>& names = expected_feature_names;
  if (!json.is_object()) {
    return Status::InvalidArgument("rules: expected an object {feature_count, features, rules}");
  }
  for (const char* field : {"feature_count", "features", "rules"}) {
    if (!json.contains(field)) {
      return Status::InvalidArgument(std::string("rules: missing field '") + field + "'");
    }
  }
  const nlohmann::json& count = json["feature_count"];
  if (!count.is_number_integer() || count != names.size()) {
    return Invalid("feature_count",
                   "must be " + std::to_string(names.size()) + ", got " + count.dump());
  }
  const nlohmann::json& features = json["features"];
  if (!features.is_array() || features.size() != names.size()) {
    return Invalid("features", "must list the " + std::to_string(names.size()) + " features [" +
                                   JoinNames(names) + "], got " + features.dump());
  }
  for (size_t f = 0; f < names.size(); ++f) {
    if (features[f] != names[f]) {
      return Invalid("features[" + std::to_string(f) + "]",
                     "is " + features[f].dump() + " but \"" + names[f] + "\" is expected");
    }
  }
  const nlohmann::json& rule_list = json["rules"];
  if (!rule_list.is_array()) return Invalid("rules", "must be an array of rules");
  std::vector<Rule> rules(rule_list.size());
  for (size_t r = 0; r < rules.size(); ++r) {
    Status status = ReadRule(rule_list[r], names, "rules[" + std::to_string(r) + "]", &rules[r]);
    if (!status.ok()) return status;
  }
  return TreeFromRules(static_cast<int>(names.size()), rules);
}

FlatClassifier::FlatClassifier()
    : nodes_{{std::numeric_limits<float>::quiet_NaN(), 0, -1, 0}}, depth_(0) {}

FlatClassifier::FlatClassifier(const DecisionTree& tree) : FlatClassifier() {
  const std::vector<TreeNode>& nodes = tree.nodes();
  if (nodes.empty()) return;
  nodes_.clear();
  // order[i] is the tree node at flat position i; children are appended as a pair, so right sits
  // at left + 1 and positions come out breadth-first.
  std::vector<int32_t> order = {0};
  std::vector<int> level = {0};
  for (size_t at = 0; at < order.size(); ++at) {
    const TreeNode& node = nodes[order[at]];
    depth_ = std::max(depth_, level[at]);
    if (node.is_leaf()) {
      nodes_.push_back(
          {std::numeric_limits<float>::quiet_NaN(), 0, static_cast<int32_t>(at) - 1, node.label()});
    } else {
      nodes_.push_back({node.threshold, node.feature, static_cast<int32_t>(order.size()), 0});
      order.push_back(node.left);
      order.push_back(node.right);
      level.push_back(level[at] + 1);
      level.push_back(level[at] + 1);
    }
  }
}

uint8_t FlatClassifier::Predict(const float* row) const {
  const Node* nodes = nodes_.data();
  int32_t at = 0;
  for (int step = 0; step < depth_; ++step) {
    at = nodes[at].left + !(row[nodes[at].feature] <= nodes[at].threshold);
  }
  return static_cast<uint8_t>(nodes[at].label);
}

template <bool kStore>
int64_t FlatClassifier::Run(const float* rows, int64_t n, int stride, uint8_t* labels_out) const {
  // Eight independent walks in lock step hide the load-compare-load latency of each step.
  constexpr int kLanes = 8;
  const Node* nodes = nodes_.data();
  int64_t ones = 0;
  int64_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    const float* row[kLanes];
    int32_t at[kLanes];
#pragma GCC unroll 8
    for (int k = 0; k < kLanes; ++k) {
      row[k] = rows + (i + k) * stride;
      at[k] = 0;
    }
    for (int step = 0; step < depth_; ++step) {
#pragma GCC unroll 8
      for (int k = 0; k < kLanes; ++k) {
        const Node& node = nodes[at[k]];
        at[k] = node.left + !(row[k][node.feature] <= node.threshold);
      }
    }
#pragma GCC unroll 8
    for (int k = 0; k < kLanes; ++k) {
      const uint32_t label = nodes[at[k]].label;
      if constexpr (kStore) labels_out[i + k] = static_cast<uint8_t>(label);
      ones += label;
    }
  }
  for (; i < n; ++i) {
    const uint8_t label = Predict(rows + i * stride);
    if constexpr (kStore) labels_out[i] = label;
    ones += label;
  }
  return ones;
}

int64_t FlatClassifier::PredictBatch(const float* rows, int64_t n, int stride,
                                     uint8_t* labels_out) const {
  return Run<true>(rows, n, stride, labels_out);
}

int64_t FlatClassifier::CountStructured(const float* rows, int64_t n, int stride) const {
  return Run<false>(rows, n, stride, nullptr);
}

}  // namespace comot
