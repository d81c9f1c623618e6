#include "engine/boids/boid_simulator.h"

#include <cmath>
#include <numbers>

namespace comot {
namespace {

// Mirrors a coordinate that left [0, extent] back inside and flips its velocity component.
void Reflect(double extent, double& p, double& v) {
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

}  // namespace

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

  const double ws = params_[Param::kWs], wa = params_[Param::kWa], wc = params_[Param::kWc];
  const double ps = params_[Param::kPs], pa = params_[Param::kPa], pc = params_[Param::kPc];
  const double vmax = params_[Param::kVmax], vmin = params_[Param::kVmin];
  const size_t n = frame_.size();
  for (size_t i = 0; i < n; ++i) {
    const double* row = f.data() + i * kRawFeatureCount;
    const double old_vx = frame_.vx[i];
    const double old_vy = frame_.vy[i];
    double vx = old_vx;
    double vy = old_vy;
    // Three draws per agent and tick, always in this order, so the stream does not depend on
    // which rules fire.
    const bool separate = rng_.Bernoulli(ps);
    const bool cohere = rng_.Bernoulli(pc);
    const bool align = rng_.Bernoulli(pa);
    if (separate) {
      vx += ws * row[kSx];
      vy += ws * row[kSy];
    }
    if (cohere) {
      vx += wc * row[kCx];
      vy += wc * row[kCy];
    }
    if (align) {
      vx += wa * row[kAx];
      vy += wa * row[kAy];
    }
    const double speed = std::sqrt(vx * vx + vy * vy);
    if (speed > vmax) {
      vx *= vmax / speed;
      vy *= vmax / speed;
    } else if (speed < vmin) {
      if (speed > 0.0) {
        vx *= vmin / speed;
        vy *= vmin / speed;
      } else {
        // The rules cancelled exactly: keep the old heading.
        const double old_speed = std::sqrt(old_vx * old_vx + old_vy * old_vy);
        vx = old_speed > 0.0 ? old_vx * vmin / old_speed : vmin;
        vy = old_speed > 0.0 ? old_vy * vmin / old_speed : 0.0;
      }
    }
    double px = frame_.x[i] + vx;
    double py = frame_.y[i] + vy;
    Reflect(arena_.width, px, vx);
    Reflect(arena_.height, py, vy);
    frame_.x[i] = px;
    frame_.y[i] = py;
    frame_.vx[i] = vx;
    frame_.vy[i] = vy;
  }
  ++tick_;
}

}  // namespace comot
