// Tuning a robot through its library (Fig. 5): the robot configuration goes into boid space (R2B),
// a tuner (CoMoT) perturbs it for at most `budget` windows on a boid swarm judged by the knowledge
// base, and the configuration it keeps comes back to robot space (B2R). Offline: no robot runs.
// Without a library the robot's values are taken as boid values (clamped to the boid bounds) and the
// result clamped to the robot's: the paper's "no transfer" baseline.
#pragma once

#include <vector>

#include "engine/boids/boid_simulator.h"
#include "engine/recognition/knowledge_base.h"
#include "engine/transfer/transfer_library.h"
#include "engine/tuning/tuner.h"

namespace comot {

struct BoidSpaceTuning {
  PlatformDescription boids = BoidPlatform();
  BoidArena arena{};
  int budget = 10;  // the paper tunes in < 10 steps
  int ticks_per_window = 10;
};

struct RobotTuning {
  SwarmParams robot_start, boid_start, boid_chosen, robot_chosen;
  std::vector<TuneStep> boid_trace;  // the tuner's steps in boid space
  double seconds = 0.0;
};

// `seed` places the boid swarm the tuner runs on.
RobotTuning TuneRobot(const TransferLibrary* library, const PlatformDescription& robot, const SwarmParams& robot_start,
                      Tuner& tuner, const KnowledgeBase& kb, const BoidSpaceTuning& spec, uint64_t seed);

}  // namespace comot
