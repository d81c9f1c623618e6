// ConfigurationEvaluator: "run this configuration for one window on the running swarm and tell me
// how structured it was". Tuners only ever talk to swarms through it, so the same tuner drives boids
// here and, behind a transfer library, robots later.
#pragma once

#include <cstdint>
#include <functional>

#include "engine/boids/boid_simulator.h"
#include "engine/platform/swarm_params.h"
#include "engine/recognition/knowledge_base.h"

namespace comot {

// Applies the configuration to the running swarm, continues it for one window and returns the
// knowledge base's structured fraction f of that window (reward = Reward(f)).
using ConfigurationEvaluator = std::function<double(const SwarmParams& params)>;

// The evaluator over a boid swarm: each call continues `sim` for `ticks` ticks.
class BoidWindowEvaluator {
 public:
  BoidWindowEvaluator(BoidSimulator& sim, const KnowledgeBase& kb, int ticks = 10)
      : sim_(sim), kb_(kb), ticks_(ticks) {}

  double operator()(const SwarmParams& params);

 private:
  BoidSimulator& sim_;
  const KnowledgeBase& kb_;
  int ticks_;
  std::vector<double> features_;
};

}  // namespace comot
