#include "engine/recognition/evaluation.h"

#include <vector>

namespace comot {
namespace {

double Ratio(int64_t numerator, int64_t denominator) {
  return denominator > 0 ? static_cast<double>(numerator) / static_cast<double>(denominator) : 0.0;
}

}  // namespace

void ConfusionMatrix::Add(bool actual, bool predicted) {
  if (actual) {
    ++(predicted ? true_positive : false_negative);
  } else {
    ++(predicted ? false_positive : true_negative);
  }
}

double ConfusionMatrix::accuracy() const { return Ratio(true_positive + true_negative, total()); }
double ConfusionMatrix::precision() const {
  return Ratio(true_positive, true_positive + false_positive);
}
double ConfusionMatrix::recall() const { return Ratio(true_positive, true_positive + false_negative); }

nlohmann::json ConfusionMatrix::ToJson() const {
  return {{"accuracy", accuracy()},
          {"precision", precision()},
          {"recall", recall()},
          {"true_positive", true_positive},
          {"false_positive", false_positive},
          {"true_negative", true_negative},
          {"false_negative", false_negative}};
}

nlohmann::json Evaluation::ToJson() const {
  nlohmann::json json = {{"rows", rows.ToJson()}, {"windows", windows.ToJson()}};
  if (agent_rows.total() > 0) json["agent_rows"] = agent_rows.ToJson();
  if (configurations.total() > 0) json["configurations"] = configurations.ToJson();
  return json;
}

Evaluation Evaluate(const KnowledgeBase& kb, const LabelledDataset& data) {
  Evaluation result;
  const int64_t per_window = data.rows_per_window();
  // Per configuration: rows labelled structured, rows predicted structured, rows.
  struct Pool {
    int64_t labelled = 0, predicted = 0, rows = 0;
  };
  std::vector<Pool> pools(data.configurations.size());
  const bool has_agent_labels = data.agent_labels.size() == static_cast<size_t>(data.rows());
  for (size_t w = 0; w < data.windows.size(); ++w) {
    const WindowRecord& window = data.windows[w];
    const float* rows = data.window_rows(w);
    int64_t predicted = 0;
    for (int64_t r = 0; r < per_window; ++r) {
      const bool structured = kb.Classify(rows + r * kRawFeatureCount) == 1;
      predicted += structured;
      if (has_agent_labels) {
        result.agent_rows.Add(data.agent_labels[static_cast<size_t>(w * per_window + r)] == 1, structured);
      }
    }
    const bool actual = window.label == 1;
    ConfusionMatrix& m = result.rows;
    if (actual) {
      m.true_positive += predicted;
      m.false_negative += per_window - predicted;
    } else {
      m.false_positive += predicted;
      m.true_negative += per_window - predicted;
    }
    result.windows.Add(actual, 2 * predicted >= per_window);
    if (window.configuration >= 0 && static_cast<size_t>(window.configuration) < pools.size()) {
      Pool& pool = pools[static_cast<size_t>(window.configuration)];
      pool.labelled += actual ? per_window : 0;
      pool.predicted += predicted;
      pool.rows += per_window;
    }
  }
  for (const Pool& pool : pools) {
    if (pool.rows > 0) result.configurations.Add(2 * pool.labelled >= pool.rows, 2 * pool.predicted >= pool.rows);
  }
  return result;
}

}  // namespace comot
