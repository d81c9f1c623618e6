#include "engine/transfer/robot_tuning.h"

#include <chrono>

#include "engine/tuning/evaluator.h"

namespace comot {

RobotTuning TuneRobot(const TransferLibrary* library, const PlatformDescription& robot, const SwarmParams& robot_start,
                      Tuner& tuner, const KnowledgeBase& kb, const BoidSpaceTuning& spec, uint64_t seed) {
  const auto started = std::chrono::steady_clock::now();
  RobotTuning t;
  t.robot_start = robot_start;
  t.boid_start = library ? library->ConfigToBoids(robot_start, spec.boids) : Clamp(spec.boids, robot_start);
  BoidSimulator sim(spec.arena, t.boid_start, seed);
  BoidWindowEvaluator evaluate(sim, kb, spec.ticks_per_window);
  TuneResult result = tuner.Tune(t.boid_start, spec.boids, spec.budget, std::ref(evaluate));
  t.boid_chosen = result.chosen;
  t.boid_trace = std::move(result.trace);
  t.robot_chosen = library ? library->ConfigToRobot(t.boid_chosen, robot) : Clamp(robot, t.boid_chosen);
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return t;
}

}  // namespace comot
