#include "engine/transfer/robot_recognition.h"

#include "engine/features/temporal_features.h"
#include "engine/platform/trajectory_features.h"

namespace comot {

Status CheckCompatible(const KnowledgeBase& kb, const TransferLibrary* library) {
  if (library == nullptr || library->options.view == FeatureView::kRaw12 || library->options.view == kb.view()) {
    return Status::Ok();
  }
  return Status::FailedPrecondition("the library maps the '" + std::string(ViewName(library->options.view)) +
                                    "' view but the knowledge base reads '" + std::string(ViewName(kb.view())) + "'");
}

double RobotStructuredFraction(std::span<const double> raw_rows, const KnowledgeBase& kb,
                               const TransferLibrary* library) {
  const size_t n = raw_rows.size() / kRawFeatureCount;
  if (n == 0) return 0.0;
  if (library == nullptr) return kb.StructuredFraction(raw_rows);
  if (library->options.view == FeatureView::kRaw12) {
    std::vector<double> mapped(raw_rows.begin(), raw_rows.end());
    library->FeaturesToBoids(mapped.data(), n);
    return kb.StructuredFraction(mapped);
  }
  const int width = ViewWidth(kb.view());
  std::vector<double> view_rows(n * static_cast<size_t>(width));
  for (size_t r = 0; r < n; ++r) ProjectRow(kb.view(), raw_rows.data() + r * kRawFeatureCount, view_rows.data() + r * width);
  library->FeaturesToBoids(view_rows.data(), n);
  const std::vector<float> rows(view_rows.begin(), view_rows.end());
  return kb.StructuredFractionOfViewRows(rows.data(), static_cast<int64_t>(n));
}

std::vector<double> RobotWindowFractions(std::span<const double> raw_rows, size_t rows_per_window,
                                         const KnowledgeBase& kb, const TransferLibrary* library) {
  std::vector<double> fractions;
  const size_t window_values = rows_per_window * kRawFeatureCount;
  for (size_t first = 0; window_values > 0 && first + window_values <= raw_rows.size(); first += window_values) {
    fractions.push_back(RobotStructuredFraction(raw_rows.subspan(first, window_values), kb, library));
  }
  return fractions;
}

Result<RobotEpisode> RunRobotEpisode(const RunOnPlatform& run, const SwarmParams& params, int windows,
                                     int ticks_per_window, const KnowledgeBase& kb, const TransferLibrary* library) {
  COMOT_RETURN_IF_ERROR(CheckCompatible(kb, library));
  Result<Trajectory> trajectory = run(params, windows * ticks_per_window);
  if (!trajectory.ok()) return trajectory.status();
  if (trajectory->frames.empty()) return Status::FailedPrecondition("the run reported no frames");
  RobotEpisode episode;
  const size_t robots = trajectory->frames[0].swarm.size();
  episode.window_fractions = RobotWindowFractions(TrajectoryFeatures(*trajectory, params),
                                                  robots * static_cast<size_t>(ticks_per_window), kb, library);
  for (double f : episode.window_fractions) episode.cumulative_reward += Reward(f);
  episode.trajectory = std::move(*trajectory);
  return episode;
}

RecognitionScores EvaluateRecognition(const RobotDataset& data, const KnowledgeBase& kb,
                                      const TransferLibrary* library) {
  RecognitionScores scores;
  double row_tp = 0, row_fp = 0, row_fn = 0, rows = 0, row_right = 0;
  int tp = 0, fp = 0, fn = 0, right = 0;
  for (const RobotBehaviour& b : data.behaviours) {
    const double f = RobotStructuredFraction(b.raw_rows, kb, library);
    scores.behaviour_fractions.push_back(f);
    const double n = static_cast<double>(b.rows()), structured = f * n;
    rows += n;
    if (b.collective) {
      row_tp += structured;
      row_fn += n - structured;
      row_right += structured;
    } else {
      row_fp += structured;
      row_right += n - structured;
    }
    const bool predicted = f >= 0.5;
    tp += predicted && b.collective;
    fp += predicted && !b.collective;
    fn += !predicted && b.collective;
    right += predicted == b.collective;
  }
  const auto ratio = [](double a, double b) { return b > 0 ? a / b : 0.0; };
  scores.row_accuracy = ratio(row_right, rows);
  scores.row_precision = ratio(row_tp, row_tp + row_fp);
  scores.row_recall = ratio(row_tp, row_tp + row_fn);
  scores.behaviour_accuracy = ratio(right, static_cast<double>(data.behaviours.size()));
  scores.behaviour_precision = ratio(tp, tp + fp);
  scores.behaviour_recall = ratio(tp, tp + fn);
  return scores;
}

}  // namespace comot
