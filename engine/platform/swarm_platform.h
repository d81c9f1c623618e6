// SwarmPlatform: a swarm that can be told a configuration and run for a number of control ticks —
// boids, a simulated robot swarm, or real robots behind a gateway. Transfer experiments and
// gateways run the same code over this interface (the ARGoS idea: robots and physics engines as
// plugins behind one interface).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "engine/common/status.h"
#include "engine/features/temporal_features.h"
#include "engine/platform/platform_description.h"

namespace comot {

// One control tick of the whole swarm, in platform units: positions, velocities and headings
// (radians, counter-clockwise from +x) as the robots report them, and the time since the run began.
struct TrajectoryFrame {
  double seconds = 0.0;
  SwarmFrame swarm;
  std::vector<double> heading;
};

struct Trajectory {
  std::vector<TrajectoryFrame> frames;
};

class SwarmPlatform {
 public:
  virtual ~SwarmPlatform() = default;
  virtual const PlatformDescription& description() const = 0;
  // Places the robots anew; everything random afterwards derives from `seed`.
  virtual void Reset(uint64_t seed) = 0;
  // Applies `params` (within the description's bounds) and continues the running swarm for `ticks`
  // control ticks, returning the state after each tick.
  virtual Trajectory Run(const SwarmParams& params, int ticks) = 0;
  // Real robots can be lost (a dropped radio link, a flat battery): then why, naming the robot, and
  // the frames Run returned since are not to be trusted. Simulations are always healthy.
  virtual Status health() const { return Status::Ok(); }
  // Stops the robots where they are: after a run, a failure or a cancellation.
  virtual void Stop() {}
};

// How callers run a configuration on a platform without owning it: a simulation here, a gateway
// behind the server there. Runs `ticks` control ticks from a fresh placement of the robots.
using RunOnPlatform = std::function<Result<Trajectory>(const SwarmParams& params, int ticks)>;

}  // namespace comot
