// BoidSimulator: point-mass boids under the Boid Guidance Algorithm (DESIGN §3.1).
//
// Each tick, for every agent independently, separation is applied with probability Ps, cohesion with
// Pc and alignment with Pa:  v ← v + Ws·S + Wc·C + Wa·A  (Eq. 1), the speed is clamped to
// [Vmin, Vmax], p ← p + v (Eq. 2), and walls reflect. Updates are synchronous: every agent reacts
// to the frame the tick started from. Parameters can change between ticks without resetting the
// swarm, which is how CoMoT perturbs a running swarm.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/common/rng.h"
#include "engine/features/temporal_features.h"
#include "engine/platform/swarm_params.h"

namespace comot {

// The arena's walls: mirrors a coordinate that left [0, extent] back inside and flips its velocity
// component.
void ReflectOffWall(double extent, double& p, double& v);

struct BoidArena {
  int agents = 200;
  double width = 1000.0;
  double height = 1000.0;
};

class BoidSimulator {
 public:
  // Places agents uniformly in the arena with uniform headings and speeds in [Vmin, Vmax].
  BoidSimulator(const BoidArena& arena, const SwarmParams& params, uint64_t seed);

  // Continues the running swarm under new parameters (expected clamped to the platform bounds).
  void SetParams(const SwarmParams& params) { params_ = params; }

  // Advances one tick. If `features` is non-null it receives the 12 raw features of the frame the
  // tick started from, i.e. the vectors the rule acted on (row-major, agents × 12).
  void Step(std::vector<double>* features = nullptr);

  const SwarmFrame& frame() const { return frame_; }
  const SwarmParams& params() const { return params_; }
  const BoidArena& arena() const { return arena_; }
  int64_t tick() const { return tick_; }

 private:
  BoidArena arena_;
  SwarmParams params_;
  Rng rng_;
  SwarmFrame frame_;
  FeatureExtractor extractor_;
  std::vector<double> scratch_features_;
  int64_t tick_ = 0;
};

}  // namespace comot
