// BoltFleet: the BOLTs the lab controller (sphero_swarm.h) drives — simulated ones
// (SimulatedBoltFleet below: the command-level model) or real ones over Bluetooth LE
// (ble/ble_bolt_fleet.h). One controller, two robot back ends, as ARGoS hosts one controller on a
// simulated and a real robot: the controller sees only what a real BOLT offers — "drive with
// heading" and the streamed locator, velocity and yaw.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "engine/common/rng.h"
#include "engine/common/status.h"
#include "robot_gateways/sphero/sphero_bolt_model.h"

namespace comot {

// Where a robot stands in the arena when its locator is reset: the locator's (0, 0).
struct BoltStart {
  double x = 0.0, y = 0.0;  // m, arena frame
};

class BoltFleet {
 public:
  virtual ~BoltFleet() = default;
  virtual size_t size() const = 0;
  // Starts a run: the robots' locators are reset where they stand, which `starts` (one per robot)
  // says. Simulated robots are first placed anew, drawing from `placement`; real ones stay where
  // they are (the lab placed them) and ignore it.
  virtual std::vector<BoltStart> Place(Rng& placement) = 0;
  // What each robot streamed last (locator relative to its start).
  virtual std::vector<SpheroReport> Sense() = 0;
  // "Drive with heading", speed 0–255 and heading 0–359 degrees.
  virtual void Drive(size_t robot, int speed, int heading_degrees) = 0;
  // Lets `seconds` of robot time pass: a simulation integrates, real robots take that long.
  virtual void Advance(double seconds) = 0;
  // OK while every robot is there; otherwise why not, naming the robot ("SB-1A2B (C8:…) lost its
  // Bluetooth link"). A run on an unhealthy fleet fails with this message (SwarmPlatform::health).
  virtual Status health() const { return Status::Ok(); }
  // Stops every robot (speed 0): after a run, on a failure, before the gateway exits.
  virtual void Stop() {}
};

// The simulated BOLTs: SpheroBoltModels placed uniformly at least 30 cm apart and 30 cm from the
// walls, integrated in `substep_seconds` steps.
class SimulatedBoltFleet : public BoltFleet {
 public:
  SimulatedBoltFleet(int robots, double arena_width_m, double arena_height_m, SpheroBoltParameters parameters,
                     double substep_seconds);

  size_t size() const override { return static_cast<size_t>(count_); }
  std::vector<BoltStart> Place(Rng& placement) override;
  std::vector<SpheroReport> Sense() override;
  void Drive(size_t robot, int speed, int heading_degrees) override;
  void Advance(double seconds) override;

  const std::vector<SpheroBoltModel>& robots() const { return robots_; }

 private:
  int count_;
  double width_, height_;
  SpheroBoltParameters parameters_;
  double substep_seconds_;
  std::vector<SpheroBoltModel> robots_;
};

}  // namespace comot
