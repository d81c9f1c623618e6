#include "robot_gateways/pioneer_sim/pioneer_swarm.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>

#include "engine/platform/platform_description.h"

namespace comot {
namespace {

btScalar F(double v) { return static_cast<btScalar>(v); }

constexpr double kWallHeight = 0.5;
constexpr double kWallThickness = 0.2;
constexpr double kPlacementClearance = 1.0;  // m from the walls and between robots at Reset
// A sonar reading this much shorter than the known arena boundary along its cone is an echo off
// something else — another robot, which the boid rule's separation handles.
constexpr double kEchoTolerance = 0.1;  // m
// Below this speed a robot's velocity has no direction, and the boid rule would fall back to +x;
// the robot's heading stands in for it (a velocity the rules cancel keeps the robot's heading).
constexpr double kRestSpeed = 1e-3;
// Bullet's default is 10. Four keep the drive within about 1 % of its command (pioneer_sim_test)
// and cut the work of the whole simulation by 30 %; the solver dominates its cost.
constexpr int kSolverIterations = 4;

// A few dozen bodies need a few dozen contact manifolds; Bullet's default pools of 4096 would make
// every Reset clear megabytes.
btDefaultCollisionConstructionInfo SmallPools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 256;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 256;
  return info;
}

// Distance from (x, y) inside the arena [0, width] × [0, height] to its boundary along `angle`.
double RangeToBoundary(double x, double y, double angle, double width, double height) {
  const double dx = std::cos(angle), dy = std::sin(angle);
  double range = std::numeric_limits<double>::infinity();
  if (dx > 0.0) range = std::min(range, (width - x) / dx);
  if (dx < 0.0) range = std::min(range, -x / dx);
  if (dy > 0.0) range = std::min(range, (height - y) / dy);
  if (dy < 0.0) range = std::min(range, -y / dy);
  return range;
}

}  // namespace

PlatformDescription PioneerPlatform() {
  return {.name = "pioneer3dx",
          .agent_count = 8,
          .arena_width = 20.0,
          .arena_height = 20.0,
          .tick_seconds = 0.1,
          .length_unit = "m",
          .speed_unit = "m/s",
          //           Ws      Wa      Wc      Vmax        Vmin      Rs          Rc         Ra         Ps      Pc      Pa
          .bounds = {{{0, 5}, {0, 5}, {0, 5}, {0.1, 1.2}, {0, 1.2}, {0.5, 5.0}, {1, 20}, {1, 20}, {0, 1}, {0, 1}, {0, 1}}},
          // The body is 0.485 × 0.381 m (../shared/docs/pioneer-3dx.md); speeds are m/s; the drive
          // sheds speed at its 1 m/s² acceleration limit (differential_drive.h).
          .physics = {.body_length = 0.485, .speed_unit_per_second = 1.0, .max_deceleration = 1.0},
          // Links of 4 m (about eight bodies, twice the paper's presets' Ra = Rc = 2 m), six of eight
          // robots in one group, 0.3 m/s (a quarter of the top speed); contact at 0.55 m between
          // centres, a hand's breadth between bodies. Calibration: ground_truth_test and README.
          .collective = {.link_length = 4.0,
                         .min_group_share = 0.75,
                         .min_polarisation = 0.8,
                         .min_spacing_bodies = 1.5,
                         .min_speed = 0.3,
                         .contact_distance = 0.55}};
}

struct PioneerSwarm::Arena {
  btDefaultCollisionConfiguration configuration{SmallPools()};
  btCollisionDispatcher dispatcher{&configuration};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &configuration};
  btStaticPlaneShape floor_shape{btVector3(0, 0, 1), 0};
  btRigidBody floor{0, nullptr, &floor_shape};
  std::array<std::unique_ptr<btBoxShape>, 4> wall_shapes;
  std::array<std::unique_ptr<btRigidBody>, 4> walls;

  Arena(double width, double height) {
    world.setGravity(btVector3(0, 0, F(-9.81)));
    world.getSolverInfo().m_numIterations = kSolverIterations;
    // In a fixed order the solver favours whichever wheel it meets first and the robot veers a few
    // degrees per metre; a shuffled order (from the solver's own seed, so still reproducible)
    // drives straight.
    world.getSolverInfo().m_solverMode |= SOLVER_RANDMIZE_ORDER;
    floor.setFriction(1);
    world.addRigidBody(&floor, kFloorCollisionGroup, btBroadphaseProxy::AllFilter);
    const double t = kWallThickness;
    // (centre x, centre y, half x, half y): left, right, bottom, top, overlapping at the corners.
    const std::array<std::array<double, 4>, 4> boxes = {{
        {-t / 2, height / 2, t / 2, height / 2 + t},
        {width + t / 2, height / 2, t / 2, height / 2 + t},
        {width / 2, -t / 2, width / 2 + t, t / 2},
        {width / 2, height + t / 2, width / 2 + t, t / 2},
    }};
    for (size_t i = 0; i < boxes.size(); ++i) {
      const auto& b = boxes[i];
      wall_shapes[i] = std::make_unique<btBoxShape>(btVector3(F(b[2]), F(b[3]), F(kWallHeight / 2)));
      walls[i] = std::make_unique<btRigidBody>(0, nullptr, wall_shapes[i].get());
      walls[i]->setWorldTransform(btTransform(btQuaternion::getIdentity(),
                                              btVector3(F(b[0]), F(b[1]), F(kWallHeight / 2))));
      world.addRigidBody(walls[i].get());
    }
  }
  ~Arena() {
    for (auto& wall : walls) world.removeRigidBody(wall.get());
    world.removeRigidBody(&floor);
  }
};

PioneerSwarm::PioneerSwarm(const PioneerSwarmOptions& options)
    : description_(PioneerPlatform()), options_(options), rng_(0) {
  Reset(0);
}

PioneerSwarm::~PioneerSwarm() = default;

void PioneerSwarm::Reset(uint64_t seed) {
  robots_.clear();
  arena_ = std::make_unique<Arena>(description_.arena_width, description_.arena_height);
  rng_ = Rng(seed);
  ticks_ = 0;
  const int n = description_.agent_count;
  frame_.Resize(n);
  headings_.assign(n, 0.0);
  const double c = kPlacementClearance;
  const double w = description_.arena_width, h = description_.arena_height;
  const double half = options_.start_area / 2.0;
  const double x_low = options_.start_area > 0 ? std::max(c, w / 2 - half) : c;
  const double x_high = options_.start_area > 0 ? std::min(w - c, w / 2 + half) : w - c;
  const double y_low = options_.start_area > 0 ? std::max(c, h / 2 - half) : c;
  const double y_high = options_.start_area > 0 ? std::min(h - c, h / 2 + half) : h - c;
  for (int i = 0; i < n; ++i) {
    double x = 0.0, y = 0.0;
    bool clear = false;
    // Eight robots 1 m apart fill a third of a 4 × 4 m square at most: rejection ends within a few
    // dozen draws.
    while (!clear) {
      x = rng_.Uniform(x_low, x_high);
      y = rng_.Uniform(y_low, y_high);
      clear = std::all_of(robots_.begin(), robots_.end(), [&](const auto& other) {
        const PioneerState s = other->State();
        return std::hypot(s.x - x, s.y - y) >= c;
      });
    }
    const double heading = rng_.Uniform(-std::numbers::pi, std::numbers::pi);
    robots_.push_back(
        std::make_unique<PioneerRobot>(&arena_->world, options_.drive, x, y, heading));
  }
  for (auto& robot : robots_) robot->ReadSonars(arena_->world);
}

Trajectory PioneerSwarm::Run(const SwarmParams& params, int ticks) {
  const SwarmParams p = Clamp(description_, params);
  Trajectory trajectory;
  trajectory.frames.reserve(ticks);
  for (int t = 0; t < ticks; ++t) {
    CommandBoids(p);
    StepTick();
    trajectory.frames.push_back(Frame());
  }
  return trajectory;
}

Trajectory PioneerSwarm::DriveOpenLoop(int robot, double v, double omega, int ticks) {
  for (int i = 0; i < robot_count(); ++i) {
    robots_[i]->CommandWheels(i == robot ? pioneer::ToWheels({v, omega}, options_.drive)
                                         : pioneer::WheelSpeeds{});
  }
  Trajectory trajectory;
  trajectory.frames.reserve(ticks);
  for (int t = 0; t < ticks; ++t) {
    StepTick();
    trajectory.frames.push_back(Frame());
  }
  return trajectory;
}

void PioneerSwarm::PlaceRobot(int robot, double x, double y, double heading) {
  robots_[robot]->SetPose(x, y, heading);
  for (auto& r : robots_) r->ReadSonars(arena_->world);
}

void PioneerSwarm::StepTick() {
  for (int step = 0; step < kStepsPerTick; ++step) {
    for (auto& robot : robots_) robot->UpdateMotors(kPhysicsStep);
    arena_->world.stepSimulation(F(kPhysicsStep), 0, F(kPhysicsStep));
  }
  ++ticks_;
  for (auto& robot : robots_) robot->ReadSonars(arena_->world);
}

void PioneerSwarm::CommandBoids(const SwarmParams& params) {
  const int n = robot_count();
  for (int i = 0; i < n; ++i) {
    const PioneerState s = robots_[i]->State();
    frame_.x[i] = s.x;
    frame_.y[i] = s.y;
    frame_.vx[i] = s.vx;
    frame_.vy[i] = s.vy;
    headings_[i] = s.heading;
  }
  extractor_.Compute(frame_, RadiiOf(params), &features_);
  for (int i = 0; i < n; ++i) {
    std::array<double, kRawFeatureCount> row;
    std::copy_n(features_.begin() + i * kRawFeatureCount, kRawFeatureCount, row.begin());
    if (std::hypot(row[kVx], row[kVy]) < kRestSpeed) {
      row[kVx] = kRestSpeed * std::cos(headings_[i]);
      row[kVy] = kRestSpeed * std::sin(headings_[i]);
    }
    const Velocity boid = DesiredVelocity(row.data(), params, rng_);
    const Velocity push = WallPush(i);
    const pioneer::UnicycleCommand command =
        pioneer::TrackVelocity(boid.x + push.x, boid.y + push.y, headings_[i],
                               params[Param::kVmax], options_.drive);
    robots_[i]->CommandWheels(pioneer::ToWheels(command, options_.drive));
  }
}

Velocity PioneerSwarm::WallPush(int index) const {
  const PioneerRobot& robot = *robots_[index];
  const double x = frame_.x[index], y = frame_.y[index], heading = headings_[index];
  const double cos_h = std::cos(heading), sin_h = std::sin(heading);
  const double margin = options_.wall_margin;
  double px = 0.0, py = 0.0;
  double nearest = margin;
  for (int k = 0; k < PioneerRobot::kSonarCount; ++k) {
    const double range = robot.Sonar(k);
    if (range >= margin) continue;
    const SonarMount& m = PioneerRobot::SonarMounts()[k];
    const double axis = heading + m.heading;
    const double sx = x + cos_h * m.x - sin_h * m.y, sy = y + sin_h * m.x + cos_h * m.y;
    double expected = PioneerRobot::kSonarRange;
    for (const double offset : PioneerRobot::kSonarRayOffsets) {
      expected = std::min(expected, RangeToBoundary(sx, sy, axis + offset, description_.arena_width,
                                                    description_.arena_height));
    }
    if (range < expected - kEchoTolerance) continue;
    // Nearer echoes count more in the direction of the push.
    const double weight = 1.0 - range / margin;
    px -= weight * std::cos(axis);
    py -= weight * std::sin(axis);
    nearest = std::min(nearest, range);
  }
  const double norm = std::hypot(px, py);
  if (norm == 0.0) return {};
  const double speed = options_.wall_gain * (1.0 - nearest / margin);
  return {speed * px / norm, speed * py / norm};
}

TrajectoryFrame PioneerSwarm::Frame() const {
  TrajectoryFrame f;
  f.seconds = seconds();
  f.swarm.Resize(robots_.size());
  f.heading.resize(robots_.size());
  for (size_t i = 0; i < robots_.size(); ++i) {
    const PioneerState s = robots_[i]->State();
    f.swarm.x[i] = s.x;
    f.swarm.y[i] = s.y;
    f.swarm.vx[i] = s.vx;
    f.swarm.vy[i] = s.vy;
    f.heading[i] = s.heading;
  }
  return f;
}

}  // namespace comot
