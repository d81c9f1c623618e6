// KnowledgeBase: the pruned decision tree that recognises structured (swarming) motion per agent and
// tick, on a recorded feature view, plus the provenance of how it was made. It is the reward signal
// of CoMoT: a window's reward is r = 5·(2f − 1), f the share of its agent-rows classified structured.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/common/status.h"
#include "engine/features/feature_view.h"
#include "engine/recognition/cart.h"
#include "engine/recognition/decision_tree.h"
#include "engine/recognition/labelled_dataset.h"
#include "engine/recognition/rater.h"

namespace comot {

// Reward of a window whose agent-rows are a share `structured_fraction` structured: in [−5, 5], so a
// 100-step episode sums to [−500, 500] and [250, 500] reads as "likely collective" (paper).
inline double Reward(double structured_fraction) { return 5.0 * (2.0 * structured_fraction - 1.0); }

class KnowledgeBase {
 public:
  KnowledgeBase() = default;
  // `provenance` is free-form JSON recorded with the rules (rater, data set, training, evaluation).
  KnowledgeBase(FeatureView view, DecisionTree tree, nlohmann::json provenance = nlohmann::json::object());

  FeatureView view() const { return view_; }
  const DecisionTree& tree() const { return tree_; }
  const nlohmann::json& provenance() const { return provenance_; }
  void set_provenance(nlohmann::json provenance) { provenance_ = std::move(provenance); }

  // Share of rows classified structured; rows are raw 12-feature rows (row-major).
  double StructuredFraction(std::span<const double> raw_rows) const;
  double StructuredFraction(const float* raw_rows, int64_t rows) const;
  uint8_t Classify(const float* raw_row) const;
  // The same on rows already in the knowledge base's view (ViewWidth(view()) values each), such as
  // robot rows a transfer library mapped into boid space.
  double StructuredFractionOfViewRows(const float* view_rows, int64_t rows) const;

  // Human-readable artefact: {"format", "view", "features", "provenance", "rules": [...]}.
  std::string ToJson() const;
  static Result<KnowledgeBase> FromJson(std::string_view text);
  // FNV-1a 64 of the view and rules, so artefacts built on a knowledge base (a policy) can check
  // they are used with the same one.
  uint64_t Hash() const;
  std::string HashHex() const;

 private:
  FeatureView view_ = FeatureView::kRecognition;
  DecisionTree tree_;
  FlatClassifier classifier_;
  nlohmann::json provenance_ = nlohmann::json::object();
};

// What each training row is labelled with.
//  kWindow: its window's label, as in the public data set (one label per swarm snapshot).
//  kAgent: the rater's verdict on that agent (LabelledDataset::agent_labels). The classifier then
//    estimates the share of agents taking part, which is exactly what the local rater thresholds;
//    with window labels, weakly flocking agents of unstructured windows pull f down in borderline
//    structured windows (held-out per-window accuracy 0.93 against 0.95 with agent labels).
enum class TrainingTarget { kWindow, kAgent };
std::string_view TargetName(TrainingTarget target);  // "window" / "agent"
std::optional<TrainingTarget> TargetFromName(std::string_view name);
// The measured better choice per rater: agent verdicts for local, window labels for global.
TrainingTarget DefaultTargetFor(RaterKind rater);

struct KnowledgeBaseTraining {
  FeatureView view = FeatureView::kRecognition;
  TrainingTarget target = TrainingTarget::kWindow;
  CartOptions cart{};
  int target_leaves = 73;  // the paper's knowledge base has 73 if-then rules
  // Candidate weights of structured rows relative to unstructured ones. Pruned to a few dozen
  // rules, the tree misses more structured rows than it invents, so a window's f runs low and
  // borderline structured windows read as unstructured; weighting structured rows up evens that
  // out. With several candidates, one tree is trained per weight and the one with the best
  // per-window accuracy on the training set is kept (no held-out data is looked at).
  std::vector<double> structured_weights = {1.0, 1.15, 1.3, 1.45, 1.6};
};

// Trains CART on the data set's rows projected onto the view and prunes it to the target size.
Result<KnowledgeBase> TrainKnowledgeBase(const LabelledDataset& train, const KnowledgeBaseTraining& options);

// Projects every raw row of the data set onto the view (row-major rows × ViewWidth(view)).
std::vector<float> ProjectRows(FeatureView view, const LabelledDataset& data);

}  // namespace comot
