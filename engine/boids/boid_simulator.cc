#include "engine/boids/boid_simulator.h"

#include <cmath>
#include <numbers>

#include "engine/boids/boid_rule.h"

namespace comot {

void ReflectOffWall(double extent, double& p, double& v) {
  if (p < 0.0) {
    p = -p;
    v = -v;
  } else if (p > extent) {
    p = 2.0 * extent - p;
    v = -v;
  }
  // A velocity larger than the arena could still leave it after one reflection.
  if (p < 0.0 || p > extent) p = std::fmod(std::fabs(p), extent);
}

BoidSimulator::BoidSimulator(const BoidArena& arena, const SwarmParams& params, uint64_t seed)
    : arena_(arena), params_(params), rng_(seed) {
  frame_.Resize(arena.agents);
  for (int i = 0; i < arena.agents; ++i) {
    frame_.x[i] = rng_.Uniform(0.0, arena.width);
    frame_.y[i] = rng_.Uniform(0.0, arena.height);
    const double heading = rng_.Uniform(0.0, 2.0 * std::numbers::pi);
    const double speed = rng_.Uniform(params[Param::kVmin], params[Param::kVmax]);
    frame_.vx[i] = speed * std::cos(heading);
    frame_.vy[i] = speed * std::sin(heading);
  }
}

void BoidSimulator::Step(std::vector<double>* features) {
  std::vector<double>& f = features ? *features : scratch_features_;
  extractor_.Compute(frame_, RadiiOf(params_), &f);

  const size_t n = frame_.size();
  for (size_t i = 0; i < n; ++i) {
    const Velocity v = DesiredVelocity(f.data() + i * kRawFeatureCount, params_, rng_);
    double vx = v.x;
    double vy = v.y;
    double px = frame_.x[i] + vx;
    double py = frame_.y[i] + vy;
    ReflectOffWall(arena_.width, px, vx);
    ReflectOffWall(arena_.height, py, vy);
    frame_.x[i] = px;
    frame_.y[i] = py;
    frame_.vx[i] = vx;
    frame_.vy[i] = vy;
  }
  ++tick_;
}

}  // namespace comot
