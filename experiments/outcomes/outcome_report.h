// docs/outcomes.md from the outcome experiment's seeds (outcome_experiment.h): issue 12's targets
// with what was measured and whether each holds, the ablation from the paper's path to the design
// one change per row, and per platform every method's tuned runs judged by the ground truth beside
// its own library's reward, its library as a judge, recognition per behaviour and growth, plus the
// presets whose paper label the ground truth does not confirm.
#pragma once

#include <string>
#include <vector>

#include "experiments/outcomes/outcome_experiment.h"

namespace comot::experiments {

// The name of the design's method in DefaultOutcomeMethods(), which the targets are checked on.
inline constexpr std::string_view kDesignMethod = "iterative verified, grounded";

struct PlatformOutcomes {
  std::string key;    // "pioneer" (the lab deployment), "pioneer-spread" or "sphero"
  std::string title;  // "Pioneer 3-DX, lab deployment (start area 4 × 4 m, soft wall push)"
  std::vector<SeedOutcome> seeds;
};

struct OutcomeReportContext {
  std::string command;  // how to regenerate
  std::string where;    // machine and time
  OutcomeSpec spec;
};

std::string OutcomeReport(const std::vector<PlatformOutcomes>& platforms, const OutcomeReportContext& context);

}  // namespace comot::experiments
