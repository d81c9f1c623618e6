// Evaluation of a knowledge base against labelled data at three levels: agent-row, window (the
// window is called structured when ≥ half its rows are) and configuration (all its windows' rows
// pooled, same rule). Rows are scored against their window's label and, where the data carries
// them, against the rater's per-agent verdicts.
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

#include "engine/recognition/knowledge_base.h"
#include "engine/recognition/labelled_dataset.h"

namespace comot {

struct ConfusionMatrix {
  int64_t true_positive = 0;
  int64_t false_positive = 0;
  int64_t true_negative = 0;
  int64_t false_negative = 0;

  void Add(bool actual, bool predicted);
  int64_t total() const { return true_positive + false_positive + true_negative + false_negative; }
  double accuracy() const;
  double precision() const;
  double recall() const;
  nlohmann::json ToJson() const;
};

struct Evaluation {
  ConfusionMatrix rows;         // against the window label of each row
  ConfusionMatrix agent_rows;   // against the rater's per-agent verdicts; empty when the data has none
  ConfusionMatrix windows;
  ConfusionMatrix configurations;  // empty when the data has no configurations
  nlohmann::json ToJson() const;
};

Evaluation Evaluate(const KnowledgeBase& kb, const LabelledDataset& data);

}  // namespace comot
