#include "engine/tuning/tuner.h"

#include "engine/platform/param_sampling.h"

namespace comot {
namespace {

TuneStep Evaluate(const SwarmParams& params, const ConfigurationEvaluator& evaluate) {
  const double f = evaluate(params);
  return {params, f, Reward(f)};
}

}  // namespace

TuneResult RandomSearchTuner::Tune(const SwarmParams& start, const PlatformDescription& platform,
                                   int budget, const ConfigurationEvaluator& evaluate) {
  TuneResult result{start, {}};
  double best = -1e300;
  for (int step = 0; step < budget; ++step) {
    const SwarmParams candidate = step == 0 ? start : SampleUniform(platform, rng_);
    result.trace.push_back(Evaluate(candidate, evaluate));
    if (result.trace.back().reward > best) {
      best = result.trace.back().reward;
      result.chosen = candidate;
    }
  }
  return result;
}

TuneResult HillClimbTuner::Tune(const SwarmParams& start, const PlatformDescription& platform, int budget,
                                const ConfigurationEvaluator& evaluate) {
  TuneResult result{start, {}};
  const SwarmParams omega = ActionScale(platform, omega_fraction_);
  double best = -1e300;
  for (int step = 0; step < budget; ++step) {
    SwarmParams candidate = result.chosen;
    if (step > 0) {
      for (int i = 0; i < kParamCount; ++i) candidate.values[i] += rng_.Uniform(-1.0, 1.0) * omega.values[i];
      candidate = Clamp(platform, candidate);
    }
    result.trace.push_back(Evaluate(candidate, evaluate));
    if (result.trace.back().reward > best) {
      best = result.trace.back().reward;
      result.chosen = candidate;
    }
  }
  return result;
}

}  // namespace comot
