#include "robot_gateways/pioneer_sim/differential_drive.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace comot::pioneer {

double WrapAngle(double radians) {
  return std::remainder(radians, 2.0 * std::numbers::pi);
}

UnicycleCommand TrackVelocity(double vx, double vy, double heading, double speed_limit,
                              const DriveLimits& limits) {
  const double speed = std::hypot(vx, vy);
  if (speed == 0.0) return {};
  const double error = WrapAngle(std::atan2(vy, vx) - heading);
  // Opposite rim accelerations give the turn-rate acceleration 2·a / track.
  const double turn_acceleration = 2.0 * limits.max_wheel_acceleration / limits.track;
  const double rate = std::min({limits.heading_gain * std::fabs(error),
                                std::sqrt(2.0 * turn_acceleration * std::fabs(error)),
                                limits.max_turn_rate});
  const double v = std::clamp(speed * std::cos(error), 0.0, std::min(speed_limit, limits.max_speed));
  return {v, std::copysign(rate, error)};
}

WheelSpeeds ToWheels(const UnicycleCommand& command, const DriveLimits& limits) {
  double turn = command.omega * limits.track / 2.0;  // rim speed of the turn
  if (std::fabs(turn) > limits.max_wheel_speed) turn = std::copysign(limits.max_wheel_speed, turn);
  const double headroom = limits.max_wheel_speed - std::fabs(turn);
  const double v = std::clamp(command.v, -headroom, headroom);
  return {(v - turn) / limits.wheel_radius, (v + turn) / limits.wheel_radius};
}

UnicycleCommand FromWheels(const WheelSpeeds& wheels, const DriveLimits& limits) {
  return {limits.wheel_radius * (wheels.left + wheels.right) / 2.0,
          limits.wheel_radius * (wheels.right - wheels.left) / limits.track};
}

WheelSpeeds LimitAcceleration(const WheelSpeeds& current, const WheelSpeeds& target, double dt,
                              const DriveLimits& limits) {
  const double step = limits.max_wheel_acceleration * dt / limits.wheel_radius;
  return {std::clamp(target.left, current.left - step, current.left + step),
          std::clamp(target.right, current.right - step, current.right + step)};
}

}  // namespace comot::pioneer
