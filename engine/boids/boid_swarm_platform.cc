#include "engine/boids/boid_swarm_platform.h"

#include <cmath>

namespace comot {

BoidSwarmPlatform::BoidSwarmPlatform(PlatformDescription description) : description_(std::move(description)) {}

void BoidSwarmPlatform::Reset(uint64_t seed) {
  seed_ = seed;
  sim_.reset();
}

Trajectory BoidSwarmPlatform::Run(const SwarmParams& params, int ticks) {
  if (!sim_) {
    sim_.emplace(BoidArena{description_.agent_count, description_.arena_width, description_.arena_height}, params,
                 seed_);
  }
  sim_->SetParams(params);
  Trajectory trajectory;
  for (int t = 0; t < ticks; ++t) {
    sim_->Step();
    TrajectoryFrame frame;
    frame.seconds = static_cast<double>(sim_->tick());
    frame.swarm = sim_->frame();
    frame.heading.resize(frame.swarm.size());
    for (size_t i = 0; i < frame.swarm.size(); ++i) frame.heading[i] = std::atan2(frame.swarm.vy[i], frame.swarm.vx[i]);
    trajectory.frames.push_back(std::move(frame));
  }
  return trajectory;
}

}  // namespace comot
