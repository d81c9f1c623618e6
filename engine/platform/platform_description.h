// PlatformDescription: what a swarm platform is (agent count, arena, control period) and the bounds
// and units of its 11 parameters. Bounds define the tuner's search space and its action scale ω.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <utility>

#include "engine/common/status.h"
#include "engine/platform/swarm_params.h"

namespace comot {

struct ParamBounds {
  double min = 0.0;
  double max = 0.0;
  double span() const { return max - min; }
};

// What collective motion means on a platform, in its own units: the thresholds of the library-free
// ground truth (engine/recognition/ground_truth.h). None depends on a configuration's radii, so no
// tuner can lower the bar by changing them. A platform with link_length 0 describes none.
struct CollectiveCriteria {
  double link_length = 0.0;         // robots nearer than this are linked; linked robots form groups
  double min_group_share = 0.75;    // of the swarm in the largest linked group
  double min_polarisation = 0.8;    // |Σ v/|v|| / N
  double min_spacing_bodies = 1.5;  // mean nearest-neighbour distance in body lengths: no pile-up
  double min_speed = 0.0;           // mean speed, speed unit: a parked swarm is not a flock
  double contact_distance = 0.0;    // nearer than this two robots (nearly) touch: the pile-up count
  double transient_seconds = 10.0;  // a behaviour is judged on its windows after this
  double min_window_share = 0.5;    // of those windows collective makes the behaviour collective

  bool described() const { return link_length > 0.0; }
};

// The robot's body as far as transfer and the ground truth need it (0 = not described).
struct RobotPhysics {
  double body_length = 0.0;          // length unit; the larger of length and width
  double speed_unit_per_second = 0.0;  // how far, in length units, one speed unit moves in a second
  double max_deceleration = 0.0;     // speed unit per second: how fast the robot can shed speed

  bool described() const { return body_length > 0.0 || speed_unit_per_second > 0.0 || max_deceleration > 0.0; }
};

// The fields of RobotPhysics and CollectiveCriteria by the names every format uses (the JSON
// description and the comot.v1 messages), so each format reads and writes them from one list.
template <typename T>
using NamedField = std::pair<std::string_view, double T::*>;
inline constexpr std::array<NamedField<RobotPhysics>, 3> kRobotPhysicsFields = {{
    {"body_length", &RobotPhysics::body_length},
    {"speed_unit_per_second", &RobotPhysics::speed_unit_per_second},
    {"max_deceleration", &RobotPhysics::max_deceleration},
}};
inline constexpr std::array<NamedField<CollectiveCriteria>, 8> kCollectiveCriteriaFields = {{
    {"link_length", &CollectiveCriteria::link_length},
    {"min_group_share", &CollectiveCriteria::min_group_share},
    {"min_polarisation", &CollectiveCriteria::min_polarisation},
    {"min_spacing_bodies", &CollectiveCriteria::min_spacing_bodies},
    {"min_speed", &CollectiveCriteria::min_speed},
    {"contact_distance", &CollectiveCriteria::contact_distance},
    {"transient_seconds", &CollectiveCriteria::transient_seconds},
    {"min_window_share", &CollectiveCriteria::min_window_share},
}};

struct PlatformDescription {
  std::string name;
  int agent_count = 0;
  // Arena [0, width] × [0, height] in `length_unit`.
  double arena_width = 0.0;
  double arena_height = 0.0;
  // Wall-clock length of one control tick; boids have none (a tick is one step).
  double tick_seconds = 0.0;
  std::string length_unit;
  std::string speed_unit;
  std::array<ParamBounds, kParamCount> bounds{};
  RobotPhysics physics{};
  CollectiveCriteria collective{};

  const ParamBounds& bound(Param p) const { return bounds[static_cast<int>(p)]; }
  // Unit of a parameter: weights and probabilities are dimensionless.
  std::string UnitOf(Param p) const;
};

// The one rule for a platform name, wherever one enters (a description, a request): 1–64
// characters of [a-z0-9_-], because names appear unescaped in URLs, file names and metric labels.
// `field` is what the message calls the name ("name" in a description).
Status ValidatePlatformName(std::string_view field, std::string_view name);

// The point-mass boid platform of DESIGN §3.1: 200 agents in 1000 × 1000 boid units.
PlatformDescription BoidPlatform();

// Clamps every parameter to its bounds, then keeps Vmin ≤ Vmax (Vmin is lowered, because Vmax is the
// parameter a platform's hardware limits).
SwarmParams Clamp(const PlatformDescription& platform, SwarmParams params);

// Rejects non-finite values and values outside the bounds, naming the first offending parameter.
Status Validate(const PlatformDescription& platform, const SwarmParams& params);

// The action scale ω: `fraction` of each parameter's range (the paper's ω is 10 % of its ranges).
SwarmParams ActionScale(const PlatformDescription& platform, double fraction = 0.1);

// Maps each parameter to [0, 1] by the bounds (the tuner's observation) and back.
SwarmParams Normalise(const PlatformDescription& platform, const SwarmParams& params);
SwarmParams Denormalise(const PlatformDescription& platform, const SwarmParams& unit);

}  // namespace comot
