#include "engine/boids/boid_rule.h"

#include <cmath>

namespace comot {

Velocity DesiredVelocity(const double* f, const SwarmParams& params, Rng& rng) {
  const double old_vx = f[kVx], old_vy = f[kVy];
  double vx = old_vx, vy = old_vy;
  const bool separate = rng.Bernoulli(params[Param::kPs]);
  const bool cohere = rng.Bernoulli(params[Param::kPc]);
  const bool align = rng.Bernoulli(params[Param::kPa]);
  if (separate) {
    vx += params[Param::kWs] * f[kSx];
    vy += params[Param::kWs] * f[kSy];
  }
  if (cohere) {
    vx += params[Param::kWc] * f[kCx];
    vy += params[Param::kWc] * f[kCy];
  }
  if (align) {
    vx += params[Param::kWa] * f[kAx];
    vy += params[Param::kWa] * f[kAy];
  }
  const double vmax = params[Param::kVmax], vmin = params[Param::kVmin];
  const double speed = std::sqrt(vx * vx + vy * vy);
  if (speed > vmax) {
    vx *= vmax / speed;
    vy *= vmax / speed;
  } else if (speed < vmin) {
    if (speed > 0.0) {
      vx *= vmin / speed;
      vy *= vmin / speed;
    } else {
      const double old_speed = std::sqrt(old_vx * old_vx + old_vy * old_vy);
      vx = old_speed > 0.0 ? old_vx * vmin / old_speed : vmin;
      vy = old_speed > 0.0 ? old_vy * vmin / old_speed : 0.0;
    }
  }
  return {vx, vy};
}

}  // namespace comot
