// PioneerRobot: one Pioneer 3-DX as Bullet rigid bodies — a box chassis carrying a low-friction
// caster sphere, two motorised cylinder wheels on hinges — with its 16 sonars as ray tests and a
// motor controller that ramps the wheels towards their command within the acceleration limit.
//
// Geometry (robot frame: x forward, y left, z up, origin on the floor under the axle midpoint):
// chassis 0.485 × 0.381 × 0.217 m, 6 cm above the floor, its centre 4 cm behind the axle; wheels of
// radius 0.0975 m at y = ±0.16 m; caster of radius 0.0375 m 0.185 m behind the axle; 9 kg in all
// (chassis 7 kg with its centre of mass 5 cm behind the axle, so the robot rests on wheels and
// caster and does not pitch forward when braking; wheels 1 kg each).
#pragma once

#include <btBulletDynamicsCommon.h>

#include <array>
#include <memory>
#include <numbers>

#include "robot_gateways/pioneer_sim/differential_drive.h"

namespace comot {

// Planar state of the robot's reference point (the axle midpoint, which odometry reports).
struct PioneerState {
  double x = 0.0, y = 0.0;    // m
  double vx = 0.0, vy = 0.0;  // m/s
  double heading = 0.0;       // rad, yaw of the chassis
};

// Where a sonar sits on the robot: position (m) and pointing direction (rad) in the robot frame.
struct SonarMount {
  double x = 0.0, y = 0.0, heading = 0.0;
};

// Collision group of the floor. Sonars are cast level and above it, so they skip it.
inline constexpr int kFloorCollisionGroup = 64;

class PioneerRobot {
 public:
  static constexpr int kSonarCount = 16;
  static constexpr double kSonarRange = 5.0;      // m: the reading when nothing echoes
  static constexpr double kSonarHeight = 0.19;    // m above the floor, mid-chassis
  // A sonar's ≈15° cone as three rays: its two edges and its axis (radians from the axis).
  static constexpr std::array<double, 3> kSonarRayOffsets = {-7.5 * std::numbers::pi / 180.0, 0.0,
                                                             7.5 * std::numbers::pi / 180.0};
  // The documented ring: front 0–7 (left to right), rear 8–15 (right to left).
  static const std::array<SonarMount, kSonarCount>& SonarMounts();

  // Builds the bodies at rest at pose (x, y, heading) and adds them to `world`, which must outlive
  // the robot.
  PioneerRobot(btDiscreteDynamicsWorld* world, const pioneer::DriveLimits& limits, double x,
               double y, double heading);
  ~PioneerRobot();
  PioneerRobot(const PioneerRobot&) = delete;
  PioneerRobot& operator=(const PioneerRobot&) = delete;

  // Teleports the robot to pose (x, y, heading), at rest, with its wheels commanded to stop.
  void SetPose(double x, double y, double heading);

  // The wheel speeds the motor controller drives towards (see UpdateMotors).
  void CommandWheels(const pioneer::WheelSpeeds& target);
  // Advances the motor controller by one physics step of `dt` seconds: the motor setpoints move
  // towards the command within the acceleration limit (per physics step, so the wheels never see
  // a jump at control ticks) and go to the hinge motors. Call before every physics step.
  void UpdateMotors(double dt);

  // Casts the sonars in `world` from the current pose: per sonar, rays across its cone in the
  // yaw-only frame (a pitching chassis must not see the floor), ignoring the robot's own bodies;
  // the reading is the nearest echo, as a real sonar's first echo.
  void ReadSonars(btCollisionWorld& world);
  // The last reading of sonar `index` (0–15), metres from the sonar; kSonarRange when nothing.
  double Sonar(int index) const { return sonar_[index]; }

  PioneerState State() const;
  // Angular speed of each wheel relative to the chassis, from the physics (positive forward).
  pioneer::WheelSpeeds MeasuredWheelSpeeds() const;
  // Cosine of the chassis tilt: 1 when upright.
  double Uprightness() const;

  bool Owns(const btCollisionObject* object) const;

 private:
  void PlaceBodies(double x, double y, double heading);

  btDiscreteDynamicsWorld* world_;
  pioneer::DriveLimits limits_;
  std::unique_ptr<btBoxShape> box_shape_;
  std::unique_ptr<btSphereShape> caster_shape_;
  std::unique_ptr<btCompoundShape> chassis_shape_;
  std::unique_ptr<btCylinderShape> wheel_shape_;
  std::unique_ptr<btRigidBody> chassis_;
  std::array<std::unique_ptr<btRigidBody>, 2> wheels_;  // left, right
  std::array<std::unique_ptr<btHingeConstraint>, 2> hinges_;
  pioneer::WheelSpeeds command_;
  pioneer::WheelSpeeds setpoint_;
  std::array<double, kSonarCount> sonar_{};
};

}  // namespace comot
