// PioneerSwarm: eight Pioneer 3-DX robots in a headless Bullet world (floor and four walls around a
// 20 × 20 m arena) behind the SwarmPlatform interface.
//
// Each 10 Hz control tick every robot runs the Boid Guidance Algorithm on what it could know — its own
// pose and velocity and the positions and velocities the others broadcast — through the engine's
// FeatureExtractor (radius-limited neighbourhoods) and DesiredVelocity, adds a reflecting term that
// pushes it away from walls its sonars see within a margin, and steers a unicycle towards the result
// (differential_drive.h); then physics runs twelve fixed 1/120 s steps. The world is rebuilt on
// every Reset, so a seed always gives the same trajectory.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/boids/boid_rule.h"
#include "engine/common/rng.h"
#include "engine/features/temporal_features.h"
#include "engine/platform/swarm_platform.h"
#include "robot_gateways/pioneer_sim/differential_drive.h"
#include "robot_gateways/pioneer_sim/pioneer_robot.h"

namespace comot {

// The Pioneer platform: 8 robots, arena [0, 20] × [0, 20] m, control at 10 Hz. Bounds: the paper's
// Table 1–2 presets use Ws ≤ 1.5, Wa ≤ 1.2 and Wc ≤ 0.5, so weights range over [0, 5] to leave the
// tuner room beyond them; Vmax ∈ [0.1, 1.2] m/s up to the robot's typical top speed (above 0.1 so a
// swarm never stands still), Vmin ∈ [0, 1.2]; Rs ∈ [0.5, 5] m, from about one robot length to the
// sonar range; Rc, Ra ∈ [1, 20] m, from two robot lengths to the whole arena; probabilities [0, 1].
PlatformDescription PioneerPlatform();

// Where the robots start and how the walls push them: the deployment. Two are documented and
// reported side by side (README, "Platforms"; docs/results.md):
//  - the default, a lab deployment: the robots start in a 4 × 4 m square in the middle of the arena,
//    as a lab sets its robots down together, and walls push softly from 5 m (at most 1 m/s, at
//    contact). Spread over 20 × 20 m, eight robots with the paper's Ra = Rc = 2 m expect 0.22
//    neighbours at the start (no neighbour in half the robot-ticks of PC1's first 30 s), and a hard
//    push splits a formed group at every wall encounter; with this deployment the collective presets
//    flock (issue 12's analysis; ground_truth_test measures it).
//  - Spread(): the earlier one — anywhere in the arena 1 m from the walls, and a hard push from 2 m
//    growing to three times the top speed, which outweighs any boid velocity from 1.3 m inwards.
struct PioneerSwarmOptions {
  pioneer::DriveLimits drive;
  // Side of the square, centred in the arena, the robots start in; 0 = the whole arena.
  double start_area = 4.0;  // m
  // Sonar echoes from walls nearer than the margin push the robot away, with a speed that grows
  // linearly from 0 at the margin to wall_gain at contact.
  double wall_margin = 5.0;  // m
  double wall_gain = 1.0;    // m/s

  static PioneerSwarmOptions Spread() { return {.drive = {}, .start_area = 0.0, .wall_margin = 2.0, .wall_gain = 3.6}; }
};

class PioneerSwarm : public SwarmPlatform {
 public:
  static constexpr double kPhysicsStep = 1.0 / 120.0;  // s
  static constexpr int kStepsPerTick = 12;             // physics steps per 0.1 s control tick

  // Builds the world as Reset(0) does.
  explicit PioneerSwarm(const PioneerSwarmOptions& options = {});
  ~PioneerSwarm() override;

  const PlatformDescription& description() const override { return description_; }
  // Rebuilds the world with the robots at random poses in the start area, at least 1 m from the walls
  // and from each other, random headings, at rest, and restarts the clock; placements and the boid
  // rule's draws come from one Rng(seed).
  void Reset(uint64_t seed) override;
  // Clamps `params` to the platform bounds and runs the boid controllers for `ticks` ticks.
  Trajectory Run(const SwarmParams& params, int ticks) override;

  // Drives robot `robot` open loop at (v, ω) — through the wheel conversion and the acceleration
  // limit, without the boid rule or walls — while the others are told to stop, for `ticks` ticks.
  Trajectory DriveOpenLoop(int robot, double v, double omega, int ticks);
  // Teleports robot `robot` to (x, y, heading), at rest, and refreshes every robot's sonars.
  void PlaceRobot(int robot, double x, double y, double heading);

  int robot_count() const { return static_cast<int>(robots_.size()); }
  const PioneerRobot& robot(int index) const { return *robots_[index]; }
  // Simulated time since the last Reset.
  double seconds() const { return static_cast<double>(ticks_) * description_.tick_seconds; }

 private:
  struct Arena;  // the Bullet world with its floor and walls

  // Twelve physics steps, then the clock and every robot's sonars.
  void StepTick();
  // The boid rule, wall reflection and steering of every robot, from the current physics state.
  void CommandBoids(const SwarmParams& params);
  // The reflecting push from the walls robot `index`'s sonars see within the margin. The robot knows
  // its pose and the arena, so an echo much nearer than the boundary is taken for another robot
  // and ignored: the boid rule's separation already handles robots.
  Velocity WallPush(int index) const;
  TrajectoryFrame Frame() const;

  PlatformDescription description_;
  PioneerSwarmOptions options_;
  Rng rng_;
  int64_t ticks_ = 0;
  FeatureExtractor extractor_;
  SwarmFrame frame_;
  std::vector<double> headings_;
  std::vector<double> features_;
  // Declared before the robots so it is destroyed after them: they remove their bodies from it.
  std::unique_ptr<Arena> arena_;
  std::vector<std::unique_ptr<PioneerRobot>> robots_;
};

}  // namespace comot
