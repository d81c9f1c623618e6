// SpheroSwarm: three simulated BOLTs in a 2 × 2 m area with virtual walls, run by the controller of
// the authors' lab's public Sphero swarm code: every 0.25 s each robot reads the locators (cm), runs
// the boid rule in centimetres and Sphero speed units (Vmin 70, Vmax 80 by default), and sends
// "drive with heading"; a virtual wall reflects the heading when the point 50 cm ahead would leave
// the area (θ → −θ at an x wall, θ → 180° − θ at a y wall) — here only while the heading points at
// that wall, so a robot the lags carried past a wall turns back in instead of being flipped outward.
//
// Frames are in platform units: positions in cm in the arena frame (each robot's locator is reset at
// its start pose and the gateway adds that offset, as API v2 cannot set a locator), velocities in
// speed units (m/s × 255 / top speed), headings as the BOLTs report them. They are what the robots
// report, drift included — the controller, like the real one, only knows the locators.
//
// The robots are a BoltFleet (bolt_fleet.h): the simulated BOLTs by default, real ones over
// Bluetooth LE with ble/ble_bolt_fleet.h — the same controller for both.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/common/rng.h"
#include "engine/features/temporal_features.h"
#include "engine/platform/swarm_platform.h"
#include "robot_gateways/sphero/bolt_fleet.h"
#include "robot_gateways/sphero/sphero_bolt_model.h"

namespace comot {

// 3 robots, 200 × 200 cm, 0.25 s ticks; W ∈ [0, 2], Vmax ∈ [20, 255], Vmin ∈ [0, 255] speed units,
// Rs ∈ [5, 100] cm, Rc, Ra ∈ [10, 200] cm, P ∈ [0, 1]. The paper's SR/SC presets lie inside.
PlatformDescription SpheroPlatform();

struct SpheroSwarmOptions {
  SpheroBoltParameters robot{};
  double look_ahead_cm = 50.0;  // virtual-wall prediction distance
  double substep_seconds = 0.05;  // model integration step inside a control tick
};

class SpheroSwarm : public SwarmPlatform {
 public:
  // The simulated BOLTs.
  explicit SpheroSwarm(SpheroSwarmOptions options = {});
  // `fleet` (options.robot and substep_seconds then unused); it must hold agent_count robots.
  SpheroSwarm(std::unique_ptr<BoltFleet> fleet, SpheroSwarmOptions options = {});

  const PlatformDescription& description() const override { return description_; }
  void Reset(uint64_t seed) override;
  Trajectory Run(const SwarmParams& params, int ticks) override;
  Status health() const override { return fleet_->health(); }
  void Stop() override { fleet_->Stop(); }

 private:
  TrajectoryFrame Observe() const;
  // Reflects a Sphero heading (degrees) off the virtual walls as the lab controller does.
  double VirtualWall(double x_cm, double y_cm, double heading_degrees) const;

  PlatformDescription description_;
  SpheroSwarmOptions options_;
  std::unique_ptr<BoltFleet> fleet_;
  std::vector<BoltStart> starts_;  // locator (0, 0) of each robot in the arena frame
  Rng rng_{1};
  FeatureExtractor extractor_;
  std::vector<double> features_;
  double seconds_ = 0.0;
};

}  // namespace comot
