#include "robot_gateways/pioneer_sim/pioneer_robot.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace comot {
namespace {

btScalar F(double v) { return static_cast<btScalar>(v); }

constexpr double kChassisLength = 0.485;
constexpr double kChassisWidth = 0.381;
constexpr double kChassisHeight = 0.217;
constexpr double kChassisClearance = 0.06;
constexpr double kChassisCentreX = -0.04;
constexpr double kComX = -0.05;
constexpr double kComZ = 0.15;
// 9 kg in all. Each wheel (hub and tyre) gets 1 kg: the iterative solver converges poorly on a
// light body between a heavy chassis and the floor, and with 0.5 kg wheels the drive's speed and
// turn-rate errors doubled at the same iteration count.
constexpr double kChassisMass = 7.0;
constexpr double kWheelMass = 1.0;
constexpr double kWheelHalfWidth = 0.0235;
constexpr double kCasterRadius = 0.0375;
constexpr double kCasterX = -0.185;
constexpr double kWheelFriction = 1.0;
// The chassis touches the floor only through the caster, which swivels and rolls: a sliding
// contact with little friction stands in for it without a ball-joint body of its own.
constexpr double kCasterFriction = 0.02;
// Stall torque per wheel: ample for the 1 m/s² ramp and for pushing against another robot.
constexpr double kMaxWheelTorque = 3.0;  // N·m
// A convex shape's collision margin rounds its edges. The chassis keeps sharp corners. The tyre's
// margin is most of its half width, a rounded tread: on a sharp cylinder the floor contact flips
// between the two rim edges and the heading jitters.
constexpr double kBoxMargin = 0.005;
constexpr double kWheelMargin = 0.02;
// The hinge motor drives the velocity of body A relative to body B about A's axis; the chassis is A,
// so a wheel turning forward (positive about the robot's +y) is a negative motor target.
constexpr double kMotorSign = -1.0;
// The wheels' collision group. Sonars skip it: the wheels lie inside the chassis outline, so an echo
// would come off the chassis first, and testing rays against cylinders is the costly part.
constexpr int kWheelCollisionGroup = 128;

// Robot-frame pose on the floor: (x, y) and a rotation about +z.
btTransform RobotFrame(double x, double y, double heading) {
  return btTransform(btQuaternion(btVector3(0, 0, 1), F(heading)), btVector3(F(x), F(y), 0));
}

btTransform Offset(double x, double y, double z) {
  return btTransform(btQuaternion::getIdentity(), btVector3(F(x), F(y), F(z)));
}

// Collects, in one broadphase query, what a robot's sonars could echo off: everything but the robot
// itself, the floor and wheels.
class EchoCandidates : public btBroadphaseAabbCallback {
 public:
  explicit EchoCandidates(const PioneerRobot* self) : self_(self) {}
  bool process(const btBroadphaseProxy* proxy) override {
    constexpr int kIgnored = kFloorCollisionGroup | kWheelCollisionGroup;
    auto* object = static_cast<btCollisionObject*>(proxy->m_clientObject);
    if ((proxy->m_collisionFilterGroup & kIgnored) == 0 && !self_->Owns(object)) {
      objects.push_back(object);
      aabb_min.push_back(proxy->m_aabbMin);
      aabb_max.push_back(proxy->m_aabbMax);
    }
    return true;
  }
  std::vector<btCollisionObject*> objects;
  std::vector<btVector3> aabb_min, aabb_max;

 private:
  const PioneerRobot* self_;
};

SonarMount Mount(double x_mm, double y_mm, double heading_deg) {
  return {x_mm / 1000.0, y_mm / 1000.0, heading_deg * std::numbers::pi / 180.0};
}

}  // namespace

const std::array<SonarMount, PioneerRobot::kSonarCount>& PioneerRobot::SonarMounts() {
  static const std::array<SonarMount, kSonarCount> mounts = {
      Mount(69, 136, 90),      Mount(114, 119, 50),     Mount(148, 78, 30),
      Mount(166, 27, 10),      Mount(166, -27, -10),    Mount(148, -78, -30),
      Mount(114, -119, -50),   Mount(69, -136, -90),    Mount(-157, -136, -90),
      Mount(-203, -119, -130), Mount(-237, -78, -150),  Mount(-255, -27, -170),
      Mount(-255, 27, 170),    Mount(-237, 78, 150),    Mount(-203, 119, 130),
      Mount(-157, 136, 90)};
  return mounts;
}

PioneerRobot::PioneerRobot(btDiscreteDynamicsWorld* world, const pioneer::DriveLimits& limits,
                           double x, double y, double heading)
    : world_(world), limits_(limits) {
  box_shape_ = std::make_unique<btBoxShape>(
      btVector3(F(kChassisLength / 2), F(kChassisWidth / 2), F(kChassisHeight / 2)));
  box_shape_->setMargin(F(kBoxMargin));
  caster_shape_ = std::make_unique<btSphereShape>(F(kCasterRadius));
  chassis_shape_ = std::make_unique<btCompoundShape>();
  // Children are placed relative to the centre of mass, the body's origin.
  chassis_shape_->addChildShape(
      Offset(kChassisCentreX - kComX, 0, kChassisClearance + kChassisHeight / 2 - kComZ),
      box_shape_.get());
  chassis_shape_->addChildShape(Offset(kCasterX - kComX, 0, kCasterRadius - kComZ),
                                caster_shape_.get());
  // btCylinderShape's axis is y: the axle.
  wheel_shape_ = std::make_unique<btCylinderShape>(
      btVector3(F(limits.wheel_radius), F(kWheelHalfWidth), F(limits.wheel_radius)));
  wheel_shape_->setMargin(F(kWheelMargin));

  // The box alone gives the chassis inertia; the caster's share is negligible.
  btVector3 chassis_inertia;
  box_shape_->calculateLocalInertia(F(kChassisMass), chassis_inertia);
  btRigidBody::btRigidBodyConstructionInfo chassis_info(F(kChassisMass), nullptr,
                                                        chassis_shape_.get(), chassis_inertia);
  chassis_info.m_friction = F(kCasterFriction);
  chassis_ = std::make_unique<btRigidBody>(chassis_info);

  btVector3 wheel_inertia;
  wheel_shape_->calculateLocalInertia(F(kWheelMass), wheel_inertia);
  btRigidBody::btRigidBodyConstructionInfo wheel_info(F(kWheelMass), nullptr, wheel_shape_.get(),
                                                      wheel_inertia);
  wheel_info.m_friction = F(kWheelFriction);
  for (auto& wheel : wheels_) {
    wheel = std::make_unique<btRigidBody>(wheel_info);
    // A wheel's precession torque when the robot turns is a few hundredths of a newton-metre, and
    // its implicit integration costs several percent of the whole simulation.
    wheel->setFlags(wheel->getFlags() & ~BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
  }

  PlaceBodies(x, y, heading);
  world_->addRigidBody(chassis_.get());
  for (auto& wheel : wheels_) {
    world_->addRigidBody(wheel.get(), kWheelCollisionGroup, btBroadphaseProxy::AllFilter);
  }
  for (int side = 0; side < 2; ++side) {
    const double wheel_y = (side == 0 ? 1.0 : -1.0) * limits.track / 2.0;
    hinges_[side] = std::make_unique<btHingeConstraint>(
        *chassis_, *wheels_[side],
        btVector3(F(-kComX), F(wheel_y), F(limits.wheel_radius - kComZ)), btVector3(0, 0, 0),
        btVector3(0, 1, 0), btVector3(0, 1, 0));
    world_->addConstraint(hinges_[side].get(), /*disableCollisionsBetweenLinkedBodies=*/true);
  }
  chassis_->setActivationState(DISABLE_DEACTIVATION);
  for (auto& wheel : wheels_) wheel->setActivationState(DISABLE_DEACTIVATION);
  UpdateMotors(0.0);
  sonar_.fill(kSonarRange);
}

PioneerRobot::~PioneerRobot() {
  for (auto& hinge : hinges_) world_->removeConstraint(hinge.get());
  for (auto& wheel : wheels_) world_->removeRigidBody(wheel.get());
  world_->removeRigidBody(chassis_.get());
}

void PioneerRobot::PlaceBodies(double x, double y, double heading) {
  const btTransform robot = RobotFrame(x, y, heading);
  chassis_->setWorldTransform(robot * Offset(kComX, 0, kComZ));
  for (int side = 0; side < 2; ++side) {
    const double wheel_y = (side == 0 ? 1.0 : -1.0) * limits_.track / 2.0;
    wheels_[side]->setWorldTransform(robot * Offset(0, wheel_y, limits_.wheel_radius));
  }
  for (btRigidBody* body : {chassis_.get(), wheels_[0].get(), wheels_[1].get()}) {
    body->setLinearVelocity(btVector3(0, 0, 0));
    body->setAngularVelocity(btVector3(0, 0, 0));
    body->clearForces();
  }
}

void PioneerRobot::SetPose(double x, double y, double heading) {
  PlaceBodies(x, y, heading);
  // Ray tests go through the broadphase, which would otherwise see the old pose until a step.
  for (btRigidBody* body : {chassis_.get(), wheels_[0].get(), wheels_[1].get()}) {
    world_->updateSingleAabb(body);
  }
  command_ = {};
  setpoint_ = {};
  UpdateMotors(0.0);
}

void PioneerRobot::CommandWheels(const pioneer::WheelSpeeds& target) { command_ = target; }

void PioneerRobot::UpdateMotors(double dt) {
  setpoint_ = pioneer::LimitAcceleration(setpoint_, command_, dt, limits_);
  const btScalar max_impulse = F(kMaxWheelTorque * dt);
  hinges_[0]->enableAngularMotor(true, F(kMotorSign * setpoint_.left), max_impulse);
  hinges_[1]->enableAngularMotor(true, F(kMotorSign * setpoint_.right), max_impulse);
}

void PioneerRobot::ReadSonars(btCollisionWorld& world) {
  const PioneerState s = State();
  const double cos_h = std::cos(s.heading), sin_h = std::sin(s.heading);
  // Everything within sonar range of any sonar (they sit within 0.3 m of the reference point).
  const double reach = kSonarRange + 0.3;
  EchoCandidates candidates(this);
  world.getBroadphase()->aabbTest(btVector3(F(s.x - reach), F(s.y - reach), F(kSonarHeight - 0.01)),
                                  btVector3(F(s.x + reach), F(s.y + reach), F(kSonarHeight + 0.01)),
                                  candidates);
  const std::array<SonarMount, kSonarCount>& mounts = SonarMounts();
  for (int i = 0; i < kSonarCount; ++i) {
    const SonarMount& m = mounts[i];
    const btVector3 from(F(s.x + cos_h * m.x - sin_h * m.y), F(s.y + sin_h * m.x + cos_h * m.y),
                         F(kSonarHeight));
    const btTransform from_transform(btQuaternion::getIdentity(), from);
    double nearest = kSonarRange;
    for (const double offset : kSonarRayOffsets) {
      const double angle = s.heading + m.heading + offset;
      const btVector3 to =
          from + btVector3(F(kSonarRange * std::cos(angle)), F(kSonarRange * std::sin(angle)), 0);
      const btTransform to_transform(btQuaternion::getIdentity(), to);
      btCollisionWorld::ClosestRayResultCallback ray(from, to);
      for (size_t c = 0; c < candidates.objects.size(); ++c) {
        // Bullet's own ray test, only for objects whose box the ray enters before the nearest
        // echo so far (what rayTest's broadphase traversal would do, once per robot instead of
        // once per ray).
        btScalar entry = 1;
        btVector3 normal;
        if (btRayAabb(from, to, candidates.aabb_min[c], candidates.aabb_max[c], entry, normal) &&
            entry < ray.m_closestHitFraction) {
          btCollisionObject* object = candidates.objects[c];
          btCollisionWorld::rayTestSingle(from_transform, to_transform, object,
                                          object->getCollisionShape(),
                                          object->getWorldTransform(), ray);
        }
      }
      if (ray.hasHit()) nearest = std::min(nearest, kSonarRange * ray.m_closestHitFraction);
    }
    sonar_[i] = nearest;
  }
}

PioneerState PioneerRobot::State() const {
  const btTransform& t = chassis_->getWorldTransform();
  // The axle midpoint relative to the centre of mass, in world axes.
  const btVector3 axle = t.getBasis() * btVector3(F(-kComX), 0, F(limits_.wheel_radius - kComZ));
  const btVector3 p = t.getOrigin() + axle;
  const btVector3 v = chassis_->getVelocityInLocalPoint(axle);
  const btVector3 forward = t.getBasis().getColumn(0);
  return {p.x(), p.y(), v.x(), v.y(), std::atan2(forward.y(), forward.x())};
}

pioneer::WheelSpeeds PioneerRobot::MeasuredWheelSpeeds() const {
  const btVector3 axle = chassis_->getWorldTransform().getBasis().getColumn(1);
  const btVector3& chassis_spin = chassis_->getAngularVelocity();
  return {(wheels_[0]->getAngularVelocity() - chassis_spin).dot(axle),
          (wheels_[1]->getAngularVelocity() - chassis_spin).dot(axle)};
}

double PioneerRobot::Uprightness() const {
  return chassis_->getWorldTransform().getBasis().getColumn(2).z();
}

bool PioneerRobot::Owns(const btCollisionObject* object) const {
  return object == chassis_.get() || object == wheels_[0].get() || object == wheels_[1].get();
}

}  // namespace comot
