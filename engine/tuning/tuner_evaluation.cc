#include "engine/tuning/tuner_evaluation.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include "engine/common/quantile.h"
#include "engine/platform/param_sampling.h"
#include "engine/recognition/window_scoring.h"

namespace comot {
namespace {

constexpr uint64_t kStartStream = 11;
constexpr uint64_t kTunerStream = 12;

StartOutcome RunStart(const TunerFactory& make_tuner, const KnowledgeBase& kb,
                      const TunerEvaluationSpec& spec, int index) {
  Rng rng = Rng::Derive(spec.seed ^ kStartStream, static_cast<uint64_t>(index));
  StartOutcome outcome;
  outcome.start = SampleUniform(spec.platform, rng);
  BoidSimulator sim(spec.arena, outcome.start, rng.Next());
  BoidWindowEvaluator evaluate(sim, kb, spec.ticks_per_window);
  std::unique_ptr<Tuner> tuner = make_tuner(Rng::Derive(spec.seed ^ kTunerStream, static_cast<uint64_t>(index)).Next());

  const auto started = std::chrono::steady_clock::now();
  const TuneResult tuned = tuner->Tune(outcome.start, spec.platform, spec.budget, std::ref(evaluate));
  outcome.tune_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  outcome.chosen = tuned.chosen;
  for (const TuneStep& step : tuned.trace) outcome.tuning_reward += step.reward;

  sim.SetParams(tuned.chosen);
  Rater rater(spec.rater);
  const EpisodeSummary episode =
      Summarise(ScoreWindows(sim, kb, rater, spec.episode_windows, spec.ticks_per_window));
  outcome.episode_reward = episode.cumulative_reward;
  outcome.rater_structured = episode.rater_structured_share();
  outcome.success = outcome.episode_reward >= spec.success_reward;
  return outcome;
}

}  // namespace

TunerEvaluation EvaluateTuner(const TunerFactory& make_tuner, const KnowledgeBase& kb,
                              const TunerEvaluationSpec& spec) {
  TunerEvaluation result;
  result.tuner = make_tuner(0)->name();
  result.outcomes.resize(static_cast<size_t>(std::max(0, spec.starts)));
  const int workers = spec.threads > 0 ? spec.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int w = 0; w < workers; ++w) {
    pool.emplace_back([&] {
      for (int i = next++; i < spec.starts; i = next++) {
        result.outcomes[static_cast<size_t>(i)] = RunStart(make_tuner, kb, spec, i);
      }
    });
  }
  for (auto& t : pool) t.join();

  std::vector<double> rewards, seconds;
  double successes = 0.0, structured = 0.0;
  for (const StartOutcome& o : result.outcomes) {
    rewards.push_back(o.episode_reward);
    seconds.push_back(o.tune_seconds);
    successes += o.success;
    structured += o.rater_structured;
  }
  const double n = std::max<double>(1.0, static_cast<double>(rewards.size()));
  result.success_rate = successes / n;
  result.mean_rater_structured = structured / n;
  double sum = 0.0;
  for (double r : rewards) sum += r;
  result.mean_episode_reward = sum / n;
  double squares = 0.0;
  for (double r : rewards) squares += (r - result.mean_episode_reward) * (r - result.mean_episode_reward);
  result.sd_episode_reward = rewards.size() > 1 ? std::sqrt(squares / (n - 1.0)) : 0.0;
  result.median_episode_reward = Quantile(rewards, 0.5);
  result.tune_seconds_p50 = Quantile(seconds, 0.5);
  result.tune_seconds_p99 = Quantile(seconds, 0.99);
  return result;
}

}  // namespace comot
