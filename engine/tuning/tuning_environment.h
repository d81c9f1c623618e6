// The CoMoT environment (DESIGN §3.4): observation = the 11 parameters mapped to [−1, 1] by the
// platform's bounds plus the last window's structured fraction f; action = a perturbation in
// [−1, 1]^11 scaled by ω (10 % of each range) and clamped to the bounds; a step continues the same
// swarm for one window; reward r = 5·(2f − 1); episodes of ≤ 100 steps from uniform random starts.
#pragma once

#include <cstdint>
#include <optional>

#include <Eigen/Dense>

#include "engine/boids/boid_simulator.h"
#include "engine/platform/platform_description.h"
#include "engine/recognition/knowledge_base.h"
#include "engine/rl/environment.h"
#include "engine/tuning/evaluator.h"

namespace comot {

inline constexpr int kTuningObservationSize = kParamCount + 1;

struct TuningSpec {
  BoidArena arena{};
  PlatformDescription platform = BoidPlatform();
  int ticks_per_step = 10;
  int max_steps = 100;
  double omega_fraction = 0.1;
};

// What the policy sees of a configuration and the last window.
Eigen::VectorXd TuningObservation(const PlatformDescription& platform, const SwarmParams& params,
                                  double last_structured_fraction);

// params + action ⊙ ω, clamped (with Vmin ≤ Vmax); action entries are clamped to [−1, 1].
SwarmParams ApplyPerturbation(const PlatformDescription& platform, const SwarmParams& params,
                              const Eigen::VectorXd& action, const SwarmParams& omega);

class TuningEnvironment : public Environment {
 public:
  TuningEnvironment(const KnowledgeBase& kb, TuningSpec spec);

  int observation_size() const override { return kTuningObservationSize; }
  int action_size() const override { return kParamCount; }
  Eigen::VectorXd Reset(uint64_t seed) override;
  Transition Step(const Eigen::VectorXd& action) override;

  const SwarmParams& params() const { return params_; }
  double last_structured_fraction() const { return last_fraction_; }

 private:
  const KnowledgeBase& kb_;
  TuningSpec spec_;
  SwarmParams omega_;
  std::optional<BoidSimulator> sim_;
  std::optional<BoidWindowEvaluator> evaluate_;
  SwarmParams params_;
  double last_fraction_ = 0.0;
  int steps_ = 0;
};

}  // namespace comot
