// The boid simulator behind the SwarmPlatform interface, so experiments treat boids like any robot
// platform (a tick is one simulation step).
#pragma once

#include <optional>

#include "engine/boids/boid_simulator.h"
#include "engine/platform/swarm_platform.h"

namespace comot {

class BoidSwarmPlatform : public SwarmPlatform {
 public:
  explicit BoidSwarmPlatform(PlatformDescription description = BoidPlatform());

  const PlatformDescription& description() const override { return description_; }
  void Reset(uint64_t seed) override;
  // The first Run after a Reset places the swarm, drawing initial speeds from its parameters.
  Trajectory Run(const SwarmParams& params, int ticks) override;

 private:
  PlatformDescription description_;
  uint64_t seed_ = 1;
  std::optional<BoidSimulator> sim_;
};

}  // namespace comot
