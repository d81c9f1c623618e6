#include "engine/recognition/window_scoring.h"

namespace comot {

WindowScore ScoreWindow(BoidSimulator& sim, const KnowledgeBase& kb, Rater& rater, int ticks,
                        const FrameObserver& observer) {
  WindowScore score;
  score.start_tick = sim.tick();
  WindowMeasures measures;
  std::vector<double> features;
  double structured = 0.0;
  for (int t = 0; t < ticks; ++t) {
    if (observer) observer(sim.frame(), sim.tick());
    measures.Add(rater.Measure(sim.frame()));
    sim.Step(&features);
    structured += kb.StructuredFraction(features);
  }
  score.measures = measures.Mean();
  score.rater_structured = rater.Structured(score.measures);
  score.structured_fraction = ticks > 0 ? structured / ticks : 0.0;
  score.reward = Reward(score.structured_fraction);
  return score;
}

std::vector<WindowScore> ScoreWindows(BoidSimulator& sim, const KnowledgeBase& kb, Rater& rater,
                                      int windows, int ticks, const FrameObserver& observer) {
  std::vector<WindowScore> scores;
  scores.reserve(static_cast<size_t>(windows));
  for (int w = 0; w < windows; ++w) scores.push_back(ScoreWindow(sim, kb, rater, ticks, observer));
  return scores;
}

EpisodeSummary Summarise(const std::vector<WindowScore>& scores) {
  EpisodeSummary s;
  for (const WindowScore& w : scores) {
    s.cumulative_reward += w.reward;
    s.rater_structured_windows += w.rater_structured;
    s.mean_structured_fraction += w.structured_fraction;
  }
  s.windows = static_cast<int>(scores.size());
  if (s.windows > 0) s.mean_structured_fraction /= s.windows;
  return s;
}

}  // namespace comot
