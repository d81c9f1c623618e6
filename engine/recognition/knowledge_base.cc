#include "engine/recognition/knowledge_base.h"

#include <algorithm>
#include <cmath>

#include "engine/common/fnv.h"
#include "engine/recognition/evaluation.h"

namespace comot {
namespace {

constexpr std::string_view kFormat = "comot.knowledge_base.v1";

}  // namespace

KnowledgeBase::KnowledgeBase(FeatureView view, DecisionTree tree, nlohmann::json provenance)
    : view_(view), tree_(std::move(tree)), classifier_(tree_), provenance_(std::move(provenance)) {}

uint8_t KnowledgeBase::Classify(const float* raw_row) const {
  float projected[kMaxViewWidth];
  ProjectRow(view_, raw_row, projected);
  return classifier_.Predict(projected);
}

namespace {

// Projects and classifies rows in stack-sized blocks, so the classifier walks several rows in lock
// step without an allocation per window.
template <typename In>
int64_t CountStructuredRows(FeatureView view, const FlatClassifier& classifier, const In* raw_rows,
                            int64_t rows) {
  constexpr int64_t kBlock = 256;
  float projected[kBlock * kMaxViewWidth];
  const int width = ViewWidth(view);
  int64_t structured = 0;
  for (int64_t first = 0; first < rows; first += kBlock) {
    const int64_t count = std::min(kBlock, rows - first);
    for (int64_t r = 0; r < count; ++r) {
      ProjectRow(view, raw_rows + (first + r) * kRawFeatureCount, projected + r * width);
    }
    structured += classifier.CountStructured(projected, count, width);
  }
  return structured;
}

}  // namespace

double KnowledgeBase::StructuredFraction(std::span<const double> raw_rows) const {
  const auto rows = static_cast<int64_t>(raw_rows.size() / kRawFeatureCount);
  if (rows == 0) return 0.0;
  return static_cast<double>(CountStructuredRows(view_, classifier_, raw_rows.data(), rows)) /
         static_cast<double>(rows);
}

double KnowledgeBase::StructuredFraction(const float* raw_rows, int64_t rows) const {
  if (rows <= 0) return 0.0;
  return static_cast<double>(CountStructuredRows(view_, classifier_, raw_rows, rows)) /
         static_cast<double>(rows);
}

double KnowledgeBase::StructuredFractionOfViewRows(const float* view_rows, int64_t rows) const {
  if (rows <= 0) return 0.0;
  return static_cast<double>(classifier_.CountStructured(view_rows, rows, ViewWidth(view_))) /
         static_cast<double>(rows);
}

std::string KnowledgeBase::ToJson() const {
  nlohmann::json json = RulesToJson(tree_, ViewFeatureNames(view_));
  json["format"] = kFormat;
  json["view"] = ViewName(view_);
  json["hash"] = HashHex();
  json["provenance"] = provenance_;
  return json.dump(1);
}

Result<KnowledgeBase> KnowledgeBase::FromJson(std::string_view text) {
  const nlohmann::json json = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (json.is_discarded()) return Status::InvalidArgument("knowledge base: not valid JSON");
  if (!json.is_object()) return Status::InvalidArgument("knowledge base: expected a JSON object");
  if (!json.contains("format") || json["format"] != kFormat) {
    return Status::InvalidArgument("knowledge base: field 'format' must be \"" + std::string(kFormat) + "\"");
  }
  if (!json.contains("view") || !json["view"].is_string()) {
    return Status::InvalidArgument("knowledge base: missing string field 'view'");
  }
  const auto view = ViewFromName(json["view"].get<std::string>());
  if (!view) {
    return Status::InvalidArgument("knowledge base: unknown view '" + json["view"].get<std::string>() +
                                   "' (expected recognition or raw12)");
  }
  Result<DecisionTree> tree = RulesFromJson(json, ViewFeatureNames(*view));
  if (!tree.ok()) return Status::InvalidArgument("knowledge base: " + tree.status().message());
  nlohmann::json provenance = json.value("provenance", nlohmann::json::object());
  KnowledgeBase kb(*view, std::move(tree).value(), std::move(provenance));
  if (json.contains("hash") && json["hash"] != kb.HashHex()) {
    return Status::InvalidArgument("knowledge base: recorded hash " + json["hash"].dump() +
                                   " does not match its rules (" + kb.HashHex() + "); the file was edited or damaged");
  }
  return kb;
}

uint64_t KnowledgeBase::Hash() const {
  return Fnv1a(RulesToJson(tree_, ViewFeatureNames(view_)).dump(), Fnv1a(ViewName(view_)));
}

std::string KnowledgeBase::HashHex() const { return comot::HashHex(Hash()); }

std::vector<float> ProjectRows(FeatureView view, const LabelledDataset& data) {
  const int width = ViewWidth(view);
  const int64_t n = data.rows();
  std::vector<float> out(static_cast<size_t>(n) * width);
  for (int64_t r = 0; r < n; ++r) ProjectRow(view, data.row(r), out.data() + r * width);
  return out;
}

std::string_view TargetName(TrainingTarget target) {
  return target == TrainingTarget::kAgent ? "agent" : "window";
}

std::optional<TrainingTarget> TargetFromName(std::string_view name) {
  if (name == "agent") return TrainingTarget::kAgent;
  if (name == "window") return TrainingTarget::kWindow;
  return std::nullopt;
}

TrainingTarget DefaultTargetFor(RaterKind rater) {
  return rater == RaterKind::kLocal ? TrainingTarget::kAgent : TrainingTarget::kWindow;
}

Result<KnowledgeBase> TrainKnowledgeBase(const LabelledDataset& train,
                                         const KnowledgeBaseTraining& options) {
  if (train.rows() == 0) return Status::InvalidArgument("the training set is empty");
  if (options.target_leaves < 1) return Status::InvalidArgument("target_leaves must be at least 1");
  std::vector<uint8_t> labels;
  if (options.target == TrainingTarget::kAgent) {
    if (train.agent_labels.size() != static_cast<size_t>(train.rows())) {
      return Status::InvalidArgument(
          "the training set has no per-agent labels (imported data has only snapshot labels): "
          "train on window labels instead");
    }
    labels = train.agent_labels;
  } else {
    labels.resize(static_cast<size_t>(train.rows()));
    for (size_t w = 0; w < train.windows.size(); ++w) {
      std::fill_n(labels.begin() + static_cast<long>(w * train.rows_per_window()),
                  train.rows_per_window(), train.windows[w].label);
    }
  }
  if (options.structured_weights.empty()) {
    return Status::InvalidArgument("give at least one structured-row weight");
  }
  const std::vector<float> rows = ProjectRows(options.view, train);
  std::vector<float> weights(labels.size());
  nlohmann::json candidates = nlohmann::json::array();
  std::optional<KnowledgeBase> best;
  double best_accuracy = -1.0;
  for (double structured_weight : options.structured_weights) {
    if (!(structured_weight > 0.0) || !std::isfinite(structured_weight)) {
      return Status::InvalidArgument("structured-row weights must be positive and finite");
    }
    for (size_t r = 0; r < labels.size(); ++r) {
      weights[r] = labels[r] ? static_cast<float>(structured_weight) : 1.0f;
    }
    Result<DecisionTree> full = TrainCart(rows.data(), train.rows(), ViewWidth(options.view),
                                          labels.data(), weights.data(), options.cart);
    if (!full.ok()) return full.status();
    KnowledgeBase kb(options.view, PruneToLeaves(*full, options.target_leaves));
    const double accuracy = Evaluate(kb, train).windows.accuracy();
    candidates.push_back({{"structured_weight", structured_weight},
                          {"full_tree_leaves", full->LeafCount()},
                          {"train_window_accuracy", accuracy}});
    if (accuracy > best_accuracy) {
      best_accuracy = accuracy;
      best = std::move(kb);
    }
  }
  nlohmann::json provenance = {
      {"training",
       {{"rows", train.rows()},
        {"target", TargetName(options.target)},
        {"target_leaves", options.target_leaves},
        {"max_depth", options.cart.max_depth},
        {"min_samples_leaf", options.cart.min_samples_leaf},
        {"max_bins", options.cart.max_bins},
        {"candidates", candidates}}}};
  for (const auto& candidate : candidates) {
    if (candidate["train_window_accuracy"] == best_accuracy) {
      provenance["training"]["structured_weight"] = candidate["structured_weight"];
      provenance["training"]["full_tree_leaves"] = candidate["full_tree_leaves"];
      break;
    }
  }
  best->set_provenance(std::move(provenance));
  return std::move(*best);
}

}  // namespace comot
