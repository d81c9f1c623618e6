#include "robot_gateways/sphero/sphero_swarm.h"

#include <cmath>
#include <numbers>

#include "engine/boids/boid_rule.h"

namespace comot {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

}  // namespace

PlatformDescription SpheroPlatform() {
  return {.name = "spherobolt",
          .agent_count = 3,
          .arena_width = 200.0,
          .arena_height = 200.0,
          .tick_seconds = 0.25,
          .length_unit = "cm",
          .speed_unit = "sphero speed unit (0-255)",
          //           Ws      Wa      Wc      Vmax       Vmin      Rs         Rc          Ra          Ps      Pc      Pa
          .bounds = {{{0, 2}, {0, 2}, {0, 2}, {20, 255}, {0, 255}, {5, 100}, {10, 200}, {10, 200}, {0, 1}, {0, 1}, {0, 1}}},
          // A BOLT is a 7.3 cm ball; 255 speed units are its 2.25 m/s top speed. Its speed follows a
          // command with τ = 0.30 s (sphero_bolt_model.h), so it stops within v·τ; a constant
          // deceleration a stops within v²/2a, the same at the lab's 80 units for a = 80 / 2τ.
          .physics = {.body_length = 7.3, .speed_unit_per_second = 225.0 / 255.0, .max_deceleration = 80.0 / 0.6},
          // Links of 60 cm (about eight bodies, as on the Pioneer), all three robots in one group,
          // 35 units (0.31 m/s); contact at 8.5 cm between centres. Spacing 1.2 bodies, not the
          // Pioneer's 1.5: bumping shells are harmless, and the tight flocks of SC1–3 and SC6 (no
          // separation, Ws ≤ 0.01) keep 1.4–2.0 bodies (ground_truth_test calibrates on the presets).
          .collective = {.link_length = 60.0,
                         .min_group_share = 1.0,
                         .min_polarisation = 0.8,
                         .min_spacing_bodies = 1.2,
                         .min_speed = 35.0,
                         .contact_distance = 8.5}};
}

SpheroSwarm::SpheroSwarm(SpheroSwarmOptions options)
    : SpheroSwarm(std::make_unique<SimulatedBoltFleet>(SpheroPlatform().agent_count, SpheroPlatform().arena_width / 100.0,
                                                       SpheroPlatform().arena_height / 100.0, options.robot,
                                                       options.substep_seconds),
                  options) {}

SpheroSwarm::SpheroSwarm(std::unique_ptr<BoltFleet> fleet, SpheroSwarmOptions options)
    : description_(SpheroPlatform()), options_(options), fleet_(std::move(fleet)) {
  Reset(1);
}

void SpheroSwarm::Reset(uint64_t seed) {
  // One stream for the placement and then the controller's probabilistic rules (Ps, Pc, Pa).
  rng_ = Rng(seed);
  starts_ = fleet_->Place(rng_);
  seconds_ = 0.0;
}

TrajectoryFrame SpheroSwarm::Observe() const {
  TrajectoryFrame frame;
  frame.seconds = seconds_;
  frame.swarm.Resize(fleet_->size());
  frame.heading.resize(fleet_->size());
  const double speed_units = 255.0 / options_.robot.top_speed;
  const std::vector<SpheroReport> reports = fleet_->Sense();
  for (size_t i = 0; i < reports.size(); ++i) {
    const SpheroReport& r = reports[i];
    frame.swarm.x[i] = 100.0 * (starts_[i].x + r.x);
    frame.swarm.y[i] = 100.0 * (starts_[i].y + r.y);
    frame.swarm.vx[i] = speed_units * r.vx;
    frame.swarm.vy[i] = speed_units * r.vy;
    frame.heading[i] = (90.0 - r.yaw_degrees) / kDegrees;  // to radians counter-clockwise from +x
  }
  return frame;
}

double SpheroSwarm::VirtualWall(double x_cm, double y_cm, double heading_degrees) const {
  const double ahead_x = x_cm + options_.look_ahead_cm * std::sin(heading_degrees / kDegrees);
  const double ahead_y = y_cm + options_.look_ahead_cm * std::cos(heading_degrees / kDegrees);
  // Reflect only a heading that points at the wall: a robot the lags carried past a wall would
  // otherwise have its inward heading flipped back outward and run off along it.
  const double dx = std::sin(heading_degrees / kDegrees), dy = std::cos(heading_degrees / kDegrees);
  double heading = heading_degrees;
  if ((ahead_x < 0.0 && dx < 0.0) || (ahead_x > description_.arena_width && dx > 0.0)) heading = -heading;
  if ((ahead_y < 0.0 && dy < 0.0) || (ahead_y > description_.arena_height && dy > 0.0)) heading = 180.0 - heading;
  return WrapDegrees(heading);
}

Trajectory SpheroSwarm::Run(const SwarmParams& params, int ticks) {
  Trajectory trajectory;
  const double tick = description_.tick_seconds;
  for (int t = 0; t < ticks; ++t) {
    const TrajectoryFrame now = Observe();
    extractor_.Compute(now.swarm, RadiiOf(params), &features_);
    for (size_t i = 0; i < fleet_->size(); ++i) {
      const Velocity v = DesiredVelocity(features_.data() + i * kRawFeatureCount, params, rng_);
      const double speed = std::hypot(v.x, v.y);
      const double heading = WrapDegrees(std::atan2(v.x, v.y) * kDegrees);
      fleet_->Drive(i, static_cast<int>(std::lround(std::min(speed, 255.0))),
                    static_cast<int>(std::lround(VirtualWall(now.swarm.x[i], now.swarm.y[i], heading))) % 360);
    }
    fleet_->Advance(tick);
    seconds_ += tick;
    trajectory.frames.push_back(Observe());
  }
  return trajectory;
}

}  // namespace comot
