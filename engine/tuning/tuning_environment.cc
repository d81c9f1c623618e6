#include "engine/tuning/tuning_environment.h"

#include <algorithm>

#include "engine/platform/param_sampling.h"

namespace comot {

Eigen::VectorXd TuningObservation(const PlatformDescription& platform, const SwarmParams& params,
                                  double last_structured_fraction) {
  const SwarmParams unit = Normalise(platform, params);
  Eigen::VectorXd observation(kTuningObservationSize);
  for (int i = 0; i < kParamCount; ++i) observation(i) = 2.0 * unit.values[i] - 1.0;
  observation(kParamCount) = 2.0 * last_structured_fraction - 1.0;
  return observation;
}

SwarmParams ApplyPerturbation(const PlatformDescription& platform, const SwarmParams& params,
                              const Eigen::VectorXd& action, const SwarmParams& omega) {
  SwarmParams next = params;
  for (int i = 0; i < kParamCount; ++i) next.values[i] += std::clamp(action(i), -1.0, 1.0) * omega.values[i];
  return Clamp(platform, next);
}

TuningEnvironment::TuningEnvironment(const KnowledgeBase& kb, TuningSpec spec)
    : kb_(kb), spec_(std::move(spec)), omega_(ActionScale(spec_.platform, spec_.omega_fraction)) {}

Eigen::VectorXd TuningEnvironment::Reset(uint64_t seed) {
  Rng rng(seed);
  params_ = SampleUniform(spec_.platform, rng);
  evaluate_.reset();
  sim_.emplace(spec_.arena, params_, rng.Next());
  evaluate_.emplace(*sim_, kb_, spec_.ticks_per_step);
  last_fraction_ = 0.0;
  steps_ = 0;
  return TuningObservation(spec_.platform, params_, last_fraction_);
}

Transition TuningEnvironment::Step(const Eigen::VectorXd& action) {
  params_ = ApplyPerturbation(spec_.platform, params_, action, omega_);
  last_fraction_ = (*evaluate_)(params_);
  ++steps_;
  return {TuningObservation(spec_.platform, params_, last_fraction_), Reward(last_fraction_),
          steps_ >= spec_.max_steps};
}

}  // namespace comot
