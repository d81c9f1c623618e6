#include "engine/recognition/knowledge_base.h"

#include <cstdio>

namespace comot {
namespace {

constexpr std::string_view kFormat = "comot.knowledge_base.v1";

uint64_t Fnv1a(std::string_view bytes, uint64_t hash = 0xcbf29ce484222325ULL) {
  for (unsigned char c : bytes) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

}  // namespace

KnowledgeBase::KnowledgeBase(FeatureView view, DecisionTree tree, nlohmann::json provenance)
    : view_(view), tree_(std::move(tree)), classifier_(tree_), provenance_(std::move(provenance)) {}

uint8_t KnowledgeBase::Classify(const float* raw_row) const {
  float projected[kRawFeatureCount];
  ProjectRow(view_, raw_row, projected);
  return classifier_.Predict(projected);
}

double KnowledgeBase::StructuredFraction(std::span<const double> raw_rows) const {
  const size_t n = raw_rows.size() / kRawFeatureCount;
  if (n == 0) return 0.0;
  int64_t structured = 0;
  float projected[kRawFeatureCount];
  for (size_t r = 0; r < n; ++r) {
    ProjectRow(view_, raw_rows.data() + r * kRawFeatureCount, projected);
    structured += classifier_.Predict(projected);
  }
  return static_cast<double>(structured) / static_cast<double>(n);
}

double KnowledgeBase::StructuredFraction(const float* raw_rows, int64_t rows) const {
  if (rows <= 0) return 0.0;
  int64_t structured = 0;
  for (int64_t r = 0; r < rows; ++r) structured += Classify(raw_rows + r * kRawFeatureCount);
  return static_cast<double>(structured) / static_cast<double>(rows);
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

std::string KnowledgeBase::HashHex() const {
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(Hash()));
  return buffer;
}

std::vector<float> ProjectRows(FeatureView view, const LabelledDataset& data) {
  const int width = ViewWidth(view);
  const int64_t n = data.rows();
  std::vector<float> out(static_cast<size_t>(n) * width);
  for (int64_t r = 0; r < n; ++r) ProjectRow(view, data.row(r), out.data() + r * width);
  return out;
}

Result<KnowledgeBase> TrainKnowledgeBase(const LabelledDataset& train,
                                         const KnowledgeBaseTraining& options) {
  if (train.rows() == 0) return Status::InvalidArgument("the training set is empty");
  if (options.target_leaves < 1) return Status::InvalidArgument("target_leaves must be at least 1");
  const std::vector<float> rows = ProjectRows(options.view, train);
  std::vector<uint8_t> labels(static_cast<size_t>(train.rows()));
  for (size_t w = 0; w < train.windows.size(); ++w) {
    std::fill_n(labels.begin() + static_cast<long>(w * train.rows_per_window()), train.rows_per_window(),
                train.windows[w].label);
  }
  Result<DecisionTree> full = TrainCart(rows.data(), train.rows(), ViewWidth(options.view),
                                        labels.data(), nullptr, options.cart);
  if (!full.ok()) return full.status();
  nlohmann::json provenance = {
      {"training",
       {{"rows", train.rows()},
        {"full_tree_leaves", full->LeafCount()},
        {"target_leaves", options.target_leaves},
        {"max_depth", options.cart.max_depth},
        {"min_samples_leaf", options.cart.min_samples_leaf},
        {"max_bins", options.cart.max_bins}}}};
  return KnowledgeBase(options.view, PruneToLeaves(*full, options.target_leaves), provenance);
}

}  // namespace comot
