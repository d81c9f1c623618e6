// The paper's own figures (../shared/seed/000_5e05f4a3a75c98a3.txt), as data both reports print
// beside ours: they come from another knowledge base, other robots (CoppeliaSim Pioneers, real
// BOLTs) and another CoMoT, so they orient rather than compare.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>

#include "experiments/extraction.h"

namespace comot::experiments {

// Table 3: accuracy, precision and recall of recognising the robot presets, per extraction.
struct PaperRecognition {
  std::string one_shot, iterative;
};
PaperRecognition PaperTable3(std::string_view platform);  // "pioneer" or "sphero"

// Fig. 8–9: mean cumulative reward (Σ 5(2f − 1) over 100 windows, judged by the paper's own
// libraries) of the six tuned random presets.
std::string PaperTunedReward(std::string_view platform, Extraction extraction);

// Table 4: coverage % and the minutes it took, of an iteratively tuned random preset.
std::optional<std::pair<double, double>> PaperCoverage(std::string_view preset);

}  // namespace comot::experiments
