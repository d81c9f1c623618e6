// Differential-drive kinematics of the Pioneer 3-DX, as pure math: a desired planar velocity becomes
// a unicycle command (v, ω), the command becomes wheel angular speeds, and wheel speeds change no
// faster than the acceleration limit. No physics here, so every conversion is unit-testable; the
// Bullet robot (pioneer_robot.h) applies the results to its hinge motors.
//
// Conventions: heading and ω counter-clockwise from +x (radians, rad/s); v along the heading (m/s);
// wheel speeds in rad/s, positive when the wheel drives the robot forward; the left wheel is at +y
// of the robot, so a positive ω needs the right wheel faster.
#pragma once

namespace comot::pioneer {

struct DriveLimits {
  double wheel_radius = 0.0975;  // m (195 mm wheels)
  double track = 0.32;           // m between wheel centres (wheels at ±0.16 m)
  // The typical maximum forward speed; commands never reverse, the boid rule only steers.
  double max_speed = 1.2;  // m/s
  // Rim speed of either wheel. Above max_speed so the robot can still turn at full speed, and well
  // under the firmware's absolute 2.2 m/s.
  double max_wheel_speed = 1.5;  // m/s
  // 300 °/s: a sensible working limit under the firmware's absolute 500 °/s.
  double max_turn_rate = 5.235987755982989;  // rad/s
  // Rim acceleration of either wheel; the Pioneer's default translational acceleration.
  double max_wheel_acceleration = 1.0;  // m/s²
  // Proportional heading gain of TrackVelocity: at 10 Hz control a 3/s gain closes 30 % of the
  // heading error per tick, fast but well inside the discrete loop's stability margin.
  double heading_gain = 3.0;  // 1/s
};

struct UnicycleCommand {
  double v = 0.0;      // m/s
  double omega = 0.0;  // rad/s
};

struct WheelSpeeds {
  double left = 0.0;   // rad/s
  double right = 0.0;  // rad/s
};

// Wraps an angle into [−π, π].
double WrapAngle(double radians);

// Steers towards the desired world velocity (vx, vy) from `heading`. ω = heading_gain · error, capped
// by max_turn_rate and by √(2·α·|error|), the fastest rate from which the wheels' acceleration
// limit α (as a turn rate) can still stop the turn at the target heading, so large errors do not
// overshoot. v = |desired| · cos(error), i.e. the desired velocity projected on the heading: it
// fades as the error grows and is 0 beyond 90° (turn in place first), then is clamped to
// [0, min(speed_limit, max_speed)].
UnicycleCommand TrackVelocity(double vx, double vy, double heading, double speed_limit,
                              const DriveLimits& limits);

// Wheel speeds (v ∓ ω·track/2) / radius. If a rim would exceed max_wheel_speed, v is reduced first
// (turning is what keeps the robot on its course), and ω only when turning alone saturates a wheel.
WheelSpeeds ToWheels(const UnicycleCommand& command, const DriveLimits& limits);

// The inverse of ToWheels without saturation: v = r·(ωl + ωr)/2, ω = r·(ωr − ωl)/track.
UnicycleCommand FromWheels(const WheelSpeeds& wheels, const DriveLimits& limits);

// Moves each wheel from `current` towards `target` by at most max_wheel_acceleration · dt of rim
// speed.
WheelSpeeds LimitAcceleration(const WheelSpeeds& current, const WheelSpeeds& target, double dt,
                              const DriveLimits& limits);

}  // namespace comot::pioneer
