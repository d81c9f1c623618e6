// The evaluation harness of DESIGN §3.4: a tuning is judged by the 100-window episode that follows
// it on the same running swarm with the chosen configuration fixed, because structure can take from
// one to more than thirty windows to form after a configuration changes.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "engine/boids/boid_simulator.h"
#include "engine/recognition/knowledge_base.h"
#include "engine/recognition/rater.h"
#include "engine/tuning/tuner.h"

namespace comot {

struct TunerEvaluationSpec {
  uint64_t seed = 9001;  // starts and swarms; keep disjoint from training seeds
  int starts = 200;
  int budget = 10;             // window evaluations the tuner may spend
  int episode_windows = 100;   // the evaluation episode after tuning
  int ticks_per_window = 10;
  double success_reward = 250.0;  // the paper's "likely collective" band starts here
  BoidArena arena{};
  PlatformDescription platform = BoidPlatform();
  RaterConfig rater{};
  int threads = 0;  // 0: one per core
};

struct StartOutcome {
  SwarmParams start;
  SwarmParams chosen;
  double tuning_reward = 0.0;      // sum of rewards inside the tuning steps
  double episode_reward = 0.0;     // cumulative reward of the evaluation episode
  double rater_structured = 0.0;   // share of the episode's windows the rater calls structured
  double tune_seconds = 0.0;
  bool success = false;
};

struct TunerEvaluation {
  std::string tuner;
  std::vector<StartOutcome> outcomes;
  double success_rate = 0.0;
  double mean_episode_reward = 0.0;
  double sd_episode_reward = 0.0;
  double median_episode_reward = 0.0;
  double mean_rater_structured = 0.0;
  double tune_seconds_p50 = 0.0;
  double tune_seconds_p99 = 0.0;
};

// Makes the tuner for one start; the seed is derived from the start so runs are reproducible.
using TunerFactory = std::function<std::unique_ptr<Tuner>(uint64_t seed)>;

// Runs every start (uniformly sampled within the bounds) through tune-then-evaluate, in parallel.
TunerEvaluation EvaluateTuner(const TunerFactory& make_tuner, const KnowledgeBase& kb,
                              const TunerEvaluationSpec& spec);

}  // namespace comot
