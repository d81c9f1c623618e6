// Recognising robot motion with the boid knowledge base: robot feature rows (platform units) are
// mapped into boid space by a library's R2B mapping and classified — the reward of a robot window,
// and Table 3's recognition of the robot presets. Without a library the rows go in as they are
// (the paper's "no transfer" baseline).
#pragma once

#include <span>
#include <vector>

#include "engine/platform/swarm_platform.h"
#include "engine/recognition/knowledge_base.h"
#include "engine/transfer/robot_data.h"
#include "engine/transfer/transfer_library.h"

namespace comot {

// A library can feed a knowledge base when it maps the raw 12 (projected onto the knowledge base's
// view after mapping) or the knowledge base's own view.
Status CheckCompatible(const KnowledgeBase& kb, const TransferLibrary* library);

// Share of rows (kRawFeatureCount values each) the knowledge base classifies structured. The
// library must be compatible.
double RobotStructuredFraction(std::span<const double> raw_rows, const KnowledgeBase& kb,
                               const TransferLibrary* library);

// The same per window of `rows_per_window` consecutive rows (robots × ticks per window); a partial
// last window is dropped.
std::vector<double> RobotWindowFractions(std::span<const double> raw_rows, size_t rows_per_window,
                                         const KnowledgeBase& kb, const TransferLibrary* library);

// A configuration run on the platform for `windows` windows and judged window by window: the
// paper's cumulative reward of a (tuned) behaviour, Fig. 8–9.
struct RobotEpisode {
  std::vector<double> window_fractions;
  double cumulative_reward = 0.0;  // Σ 5(2f − 1): [250, 500] reads as likely collective
  Trajectory trajectory;
};
Result<RobotEpisode> RunRobotEpisode(const RunOnPlatform& run, const SwarmParams& params, int windows,
                                     int ticks_per_window, const KnowledgeBase& kb, const TransferLibrary* library);

struct RecognitionScores {
  // Per row: a row is right when the knowledge base's verdict equals its behaviour's label.
  double row_accuracy = 0.0, row_precision = 0.0, row_recall = 0.0;
  // Per behaviour: collective when at least half its rows are classified structured.
  double behaviour_accuracy = 0.0, behaviour_precision = 0.0, behaviour_recall = 0.0;
  std::vector<double> behaviour_fractions;  // structured share of each behaviour's rows
};
RecognitionScores EvaluateRecognition(const RobotDataset& data, const KnowledgeBase& kb,
                                      const TransferLibrary* library);

}  // namespace comot
