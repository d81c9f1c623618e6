// Tuners: from a start configuration, spend at most `budget` window evaluations on the running
// swarm and return the configuration to keep. CoMoT is one (engine/rl); random search and
// hill-climbing are the baselines, in the same harness and budget.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/common/rng.h"
#include "engine/platform/platform_description.h"
#include "engine/tuning/evaluator.h"

namespace comot {

struct TuneStep {
  SwarmParams params;           // the configuration evaluated at this step
  double structured_fraction;  // its window's f
  double reward;                // Reward(f)
};

struct TuneResult {
  SwarmParams chosen;
  std::vector<TuneStep> trace;
};

class Tuner {
 public:
  virtual ~Tuner() = default;
  virtual std::string name() const = 0;
  // `start` must lie within the platform's bounds; every evaluated configuration does too.
  virtual TuneResult Tune(const SwarmParams& start, const PlatformDescription& platform, int budget,
                          const ConfigurationEvaluator& evaluate) = 0;
};

// Evaluates `budget` configurations drawn uniformly within the bounds (the first is the start) and
// keeps the best-rewarded.
class RandomSearchTuner : public Tuner {
 public:
  explicit RandomSearchTuner(uint64_t seed) : rng_(seed) {}
  std::string name() const override { return "random_search"; }
  TuneResult Tune(const SwarmParams& start, const PlatformDescription& platform, int budget,
                  const ConfigurationEvaluator& evaluate) override;

 private:
  Rng rng_;
};

// Starting from the start configuration, proposes the current best plus a perturbation uniform in
// [−ω, ω] (ω = 10 % of each range, the action scale CoMoT has) and keeps it when its reward is
// higher.
class HillClimbTuner : public Tuner {
 public:
  explicit HillClimbTuner(uint64_t seed, double omega_fraction = 0.1)
      : rng_(seed), omega_fraction_(omega_fraction) {}
  std::string name() const override { return "hill_climb"; }
  TuneResult Tune(const SwarmParams& start, const PlatformDescription& platform, int budget,
                  const ConfigurationEvaluator& evaluate) override;

 private:
  Rng rng_;
  double omega_fraction_;
};

// Keeps the start configuration: the untuned reference (spends no evaluations).
class UntunedTuner : public Tuner {
 public:
  std::string name() const override { return "untuned"; }
  TuneResult Tune(const SwarmParams& start, const PlatformDescription&, int,
                  const ConfigurationEvaluator&) override {
    return {start, {}};
  }
};

}  // namespace comot
