// The temporal features of a platform run: the same 12 per-agent features the boid data set holds,
// computed from the robots' reported poses and velocities with the radii of the configuration they
// ran, in platform units. What a transfer library maps into boid space.
#pragma once

#include <vector>

#include "engine/platform/swarm_params.h"
#include "engine/platform/swarm_platform.h"

namespace comot {

// frames × robots rows of kRawFeatureCount values (row-major), frame by frame.
std::vector<double> TrajectoryFeatures(const Trajectory& trajectory, const SwarmParams& params);

}  // namespace comot
