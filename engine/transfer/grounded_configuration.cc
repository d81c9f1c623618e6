#include "engine/transfer/grounded_configuration.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace comot {
namespace {

// Distance one speed unit covers in one control tick; a boid's speed is its distance per tick.
Result<double> LengthPerTickPerSpeedUnit(const PlatformDescription& p) {
  if (p.tick_seconds <= 0) return 1.0;
  if (!(p.physics.speed_unit_per_second > 0)) {
    return Status::FailedPrecondition("platform " + p.name +
                                      " does not describe how far its speed unit goes "
                                      "(physics.speed_unit_per_second): no grounded configuration transfer (describe its physics, "
                                      "or choose configuration algorithm1)");
  }
  return p.physics.speed_unit_per_second * p.tick_seconds;
}

double Density(const PlatformDescription& p) { return p.agent_count / (p.arena_width * p.arena_height); }

}  // namespace

Result<SimilarityScales> ScalesBetween(const PlatformDescription& from, const PlatformDescription& to) {
  if (!(Density(from) > 0 && std::isfinite(Density(from)) && Density(to) > 0 && std::isfinite(Density(to)))) {
    return Status::FailedPrecondition("grounded configuration transfer needs agents in a non-empty arena on both platforms");
  }
  Result<double> q_from = LengthPerTickPerSpeedUnit(from);
  if (!q_from.ok()) return q_from.status();
  Result<double> q_to = LengthPerTickPerSpeedUnit(to);
  if (!q_to.ok()) return q_to.status();
  SimilarityScales s;
  s.length = std::sqrt(Density(from) / Density(to));
  s.speed = s.length * *q_from / *q_to;
  s.weight = *q_from / *q_to;
  return s;
}

Result<TransferMapping> GroundedMapping(const PlatformDescription& from, const PlatformDescription& to) {
  Result<SimilarityScales> scales = ScalesBetween(from, to);
  if (!scales.ok()) return scales.status();
  TransferMapping m;
  m.options.mode = TransferMode::kRobust;
  m.options.selection = SimilarFeature::kSameName;
  m.source_names = m.target_names = std::vector<std::string>(kParamNames.begin(), kParamNames.end());
  for (int p = 0; p < kParamCount; ++p) {
    const Param param = static_cast<Param>(p);
    double factor = 1.0;
    if (param == Param::kRs || param == Param::kRc || param == Param::kRa) factor = scales->length;
    if (param == Param::kVmax || param == Param::kVmin) factor = scales->speed;
    if (param == Param::kWs || param == Param::kWc) factor = scales->weight;
    // The robust mapping (x − T̄)·σS/σT + S̄ with T̄ = S̄ = 0, σT = 1 and σS = factor is x · factor,
    // clamped to the source statistics' range: `to`'s bounds.
    FeatureStatistics from_side{.mean = 0.0, .mean_abs = 1.0, .sd = 1.0, .min = from.bounds[p].min, .max = from.bounds[p].max};
    FeatureStatistics to_side{.mean = 0.0, .mean_abs = factor, .sd = factor, .min = to.bounds[p].min, .max = to.bounds[p].max};
    m.features.push_back({p, p, 0.0, to_side, from_side, false});
    m.divergences.push_back(std::vector<double>(kParamCount, 0.0));
  }
  return m;
}

SwarmParams ProjectFeasible(const PlatformDescription& robot, SwarmParams params) {
  params = Clamp(robot, params);
  const RobotPhysics& physics = robot.physics;
  const bool stops = physics.body_length > 0 && physics.max_deceleration > 0 && physics.speed_unit_per_second > 0;
  // No faster than the robot can stop within the widest separation radius, nor than the strongest
  // separation can cancel there: the constraints below then fit inside the bounds.
  const double rs_max = robot.bound(Param::kRs).max, ws_max = robot.bound(Param::kWs).max;
  double vmax_feasible = ws_max * rs_max;
  if (stops && rs_max > physics.body_length) {
    vmax_feasible = std::min(vmax_feasible, std::sqrt(2.0 * physics.max_deceleration * (rs_max - physics.body_length) /
                                                      physics.speed_unit_per_second));
  }
  // A flock that may stop cannot hold its shape, and one slower than the platform's own notion of
  // moving (collective.min_speed) is parked whatever its order.
  const double moving = 1.2 * robot.collective.min_speed;
  const double vmax_floor = std::max(robot.bound(Param::kVmax).min, std::min(moving, vmax_feasible));
  params[Param::kVmax] = std::max(vmax_floor, std::min(params[Param::kVmax], vmax_feasible));
  const double vmax = params[Param::kVmax];
  params[Param::kVmin] = std::min(vmax, std::max({params[Param::kVmin], 0.5 * vmax, moving}));
  const double two_neighbours = std::sqrt(2.0 / (std::numbers::pi * Density(robot)));
  params[Param::kRa] = std::max(params[Param::kRa], two_neighbours);
  params[Param::kRc] = std::max(params[Param::kRc], two_neighbours);
  // v²/2a with v and a in speed units, times the length one speed unit covers per second.
  const double rs_floor =
      stops ? vmax * vmax / (2.0 * physics.max_deceleration) * physics.speed_unit_per_second + physics.body_length : 0.0;
  // Separation acts in the inner half of the narrower neighbourhood at most: a robot then has an
  // annulus where it aligns and coheres without being pushed out of reach (tuned Sphero
  // configurations with Rs ≈ Ra split into pairs: 9 of the 80 tuned starts of seeds 1–5 failed so).
  const double inner_half = 0.5 * std::min(params[Param::kRa], params[Param::kRc]);
  double rs = std::min(std::max(params[Param::kRs], rs_floor), std::max(rs_floor, inner_half));
  if (ws_max > 0 && vmax > ws_max * rs) {
    // The strongest separation allowed cancels full speed only from a wider radius.
    params[Param::kWs] = ws_max;
    rs = vmax / ws_max;
  } else if (rs > 0) {
    // Exactly strong enough to cancel full speed at Rs: stronger drowns alignment (tuned Pioneer
    // configurations with Ws · Rs ≈ 2–3 Vmax reached polarisation 0.4–0.6), weaker lets robots close in.
    params[Param::kWs] = vmax / rs;
  }
  params[Param::kRs] = rs;
  // Separation and cohesion act on every tick: a robot that skips cohesion drifts out of its group.
  params[Param::kPs] = 1.0;
  params[Param::kPc] = 1.0;
  if (params[Param::kRc] > 0) params[Param::kWc] = std::min(params[Param::kWc], 2.0 * vmax / params[Param::kRc]);
  return Clamp(robot, params);
}

}  // namespace comot
