// The Boid Guidance Algorithm's velocity rule (DESIGN §3.1, Eq. 1 and the speed clamp), shared by the
// boid simulator and every robot controller so presets mean the same thing on each platform.
#pragma once

#include "engine/common/rng.h"
#include "engine/features/temporal_features.h"
#include "engine/platform/swarm_params.h"

namespace comot {

struct Velocity {
  double x = 0.0;
  double y = 0.0;
};

// v + Ws·S + Wc·C + Wa·A, each term applied with its probability (three draws from `rng`, always in
// the order separation, cohesion, alignment, so the stream does not depend on which rules fire), then
// the speed clamped to [Vmin, Vmax]. `features` is the agent's row of the 12 raw features. A velocity
// the rules cancelled exactly keeps the old heading.
Velocity DesiredVelocity(const double* features, const SwarmParams& params, Rng& rng);

}  // namespace comot
