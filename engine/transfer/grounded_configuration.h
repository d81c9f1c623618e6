// Grounded configuration transfer (issue 12): the 11 parameters cross between two platforms by
// physical similarity instead of by the statistics of the robot behaviours a library happens to hold.
//
// Why: Algorithm 1 on configurations clamps every tuned value into the range of the library's robot
// behaviours, and a parameter the presets hold constant goes back to its preset value — so every
// tuned Pioneer configuration came back with Ra = Rc = 2 m and Vmax = 1, and the Sphero iterative
// library with Wa ≈ 0.02, a fixed point by construction. The bounds mapping sends minimum to minimum
// whatever the platforms' scales. Similarity needs no robot data at all, so nothing is degenerate.
//
// Similarity: a swarm is the same swarm when it has the same neighbours per radius and covers the
// same share of its neighbourhood per tick. Lengths scale by L = sqrt(ρ_from / ρ_to), ρ the agents
// per unit area of each arena (so a radius holds the same expected number of neighbours); speeds by
// L · q_from / q_to, q the distance one speed unit covers in one control tick (a boid covers its
// speed per tick); the separation and cohesion weights, which turn a length into a speed change per
// tick, by q_from / q_to; alignment weight and probabilities are dimensionless.
//
// Robot configurations that come back from boid space are then made feasible for the robot
// (ProjectFeasible), from its physics only:
//  - Vmax no more than the robot can stop within the widest separation radius it has, and than the
//    strongest separation can cancel there (a BOLT's 255 units would need 2.2 m to stop);
//  - Vmin ≥ Vmax / 2 (a flock that may stop cannot hold its shape) and Vmin ≥ 1.2 × the platform's
//    collective.min_speed (slower than that, the platform calls a swarm parked);
//  - Rs ≥ the stopping distance at Vmax plus one body, so separation starts while a robot can still
//    avoid its neighbour, and separation is always applied (Ps = 1) with Ws · Rs = Vmax: exactly
//    strong enough to cancel full speed at Rs (Rs grows when Ws reaches its bound), no stronger, so
//    it does not drown alignment;
//  - Ra, Rc ≥ the radius that holds two expected neighbours at the arena's density (π R² ρ = 2), so
//    alignment and cohesion see someone;
//  - Rs no wider than half the narrower of Ra and Rc (unless stopping needs more), so a robot has a
//    ring where it aligns and coheres without being pushed out of reach; cohesion, like separation,
//    acts on every tick (Pc = 1);
//  - Wc ≤ 2 · Vmax / Rc: cohesion towards a neighbour at the edge of Rc stays within twice the top
//    speed, so it cannot pile the swarm up.
// Inside that feasible set the two directions are exact inverses (grounded_configuration_test).
#pragma once

#include "engine/common/status.h"
#include "engine/platform/platform_description.h"
#include "engine/platform/swarm_params.h"
#include "engine/transfer/algorithm1.h"

namespace comot {

// How one platform's quantities become another's.
struct SimilarityScales {
  double length = 1.0;  // Rs, Rc, Ra
  double speed = 1.0;   // Vmax, Vmin
  double weight = 1.0;  // Ws, Wc
};

// FAILED_PRECONDITION when a platform with a clock (tick_seconds > 0) does not describe how far its
// speed unit goes (physics.speed_unit_per_second), or an arena is empty.
Result<SimilarityScales> ScalesBetween(const PlatformDescription& from, const PlatformDescription& to);

// The scaling as a TransferMapping (robust mode, one parameter to itself, clamped to `to`'s bounds),
// so a library stores and applies it like its other configuration mappings.
Result<TransferMapping> GroundedMapping(const PlatformDescription& from, const PlatformDescription& to);

// The feasibility projection above; parameters the robot's physics does not describe (body length,
// deceleration) leave their constraint out. The result is within the bounds.
SwarmParams ProjectFeasible(const PlatformDescription& robot, SwarmParams params);

}  // namespace comot
