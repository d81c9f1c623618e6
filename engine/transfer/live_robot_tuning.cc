#include "engine/transfer/live_robot_tuning.h"

#include <cmath>

#include "engine/boids/boid_simulator.h"
#include "engine/platform/trajectory_features.h"
#include "engine/transfer/robot_recognition.h"

namespace comot {

Result<LiveTuningResult> TuneWithRobots(const TransferLibrary* library, const PlatformDescription& robot,
                                        const SwarmParams& robot_start, Tuner& tuner, const KnowledgeBase& kb,
                                        int max_steps, double target_reward, const ObserveRobots& observe) {
  const PlatformDescription boids = BoidPlatform();
  LiveTuningResult result;
  Status failure;
  bool ended = false;  // converged, or the robots failed
  double best_reward = -INFINITY;
  double last_fraction = 0.0;
  std::optional<double> last_reward;
  // Once the session has ended the tuner still asks for the rest of its budget; those answers come
  // from memory, without the robots, and are not part of the result.
  const ConfigurationEvaluator robots = [&](const SwarmParams& boid_params) -> double {
    if (ended) return last_fraction;
    const LiveProposal proposal{result.steps + 1,
                                library ? library->ConfigToRobot(boid_params, robot) : Clamp(robot, boid_params),
                                boid_params, kTicksPerLiveWindow * robot.tick_seconds, last_reward};
    Result<Trajectory> window = observe(proposal);
    if (!window.ok()) {
      failure = window.status();
      ended = true;
      return last_fraction;
    }
    last_fraction = RobotStructuredFraction(TrajectoryFeatures(*window, proposal.robot_params), kb, library);
    const double reward = Reward(last_fraction);
    last_reward = reward;
    result.reward_trace.push_back(reward);
    result.steps = proposal.step;
    if (reward > best_reward) {
      best_reward = reward;
      result.robot_params = proposal.robot_params;
      result.boid_params = boid_params;
    }
    if (reward >= target_reward) {
      result.converged = true;
      ended = true;
    }
    return last_fraction;
  };
  tuner.Tune(library ? library->ConfigToBoids(robot_start, boids) : Clamp(boids, robot_start), boids, max_steps, robots);
  if (!failure.ok()) return failure;
  return result;
}

}  // namespace comot
