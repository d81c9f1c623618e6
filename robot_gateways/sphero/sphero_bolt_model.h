// SpheroBoltModel: a simulated Sphero BOLT at the command level a real one offers over Bluetooth —
// "drive with heading" (speed 0–255, heading in degrees) and locator reset — reporting what a real
// BOLT streams: locator x/y in metres, velocity in m/s, yaw in degrees. The byte protocol and the BLE
// transport sit on top of this in the gateway; a simulated robot and a real one look the same there.
//
// Kinematics: speed units map linearly to m/s with the BOLT's top speed (≈ 2.25 m/s at 255); speed
// and heading follow their commands with first-order lags; the heading is the direction of travel.
// The locator integrates the robot's own odometry, so it drifts: each metre travelled adds an
// independent Gaussian error of `drift_per_metre` (a random walk in distance). Collisions between
// robots are harmless: the shells are not modelled as obstacles, as two BOLTs bump and roll on.
// Sphero heading convention: 0° is the locator's +y ("forward" at the last yaw reset), clockwise
// positive; the locator's +x is to the right.
#pragma once

#include <cstdint>

#include "engine/common/rng.h"

namespace comot {

// A heading in degrees brought into [0, 360), the range "drive with heading" takes.
double WrapDegrees(double degrees);

struct SpheroBoltParameters {
  double top_speed = 2.25;             // m/s at speed 255
  double speed_time_constant = 0.30;   // s, first-order response of speed to the command
  double heading_time_constant = 0.15; // s, first-order response of the heading (shortest way round)
  double drift_per_metre = 0.02;       // m of locator error (standard deviation) per metre travelled
};

// What a BOLT streams with mask yaw | locator x, y | velocity x, y.
struct SpheroReport {
  double yaw_degrees = 0.0;
  double x = 0.0, y = 0.0;    // locator, m
  double vx = 0.0, vy = 0.0;  // m/s
};

class SpheroBoltModel {
 public:
  // The robot starts at rest at (x, y) metres (in the arena frame) facing `heading_degrees`.
  SpheroBoltModel(double x, double y, double heading_degrees, SpheroBoltParameters parameters, uint64_t seed);

  // Drive with heading: speed 0–255 and heading 0–359 degrees, as the command's payload carries them.
  void DriveWithHeading(int speed, int heading_degrees);
  // Reset locator: the current reported position becomes (0, 0).
  void ResetLocator();
  // Advances the model by `seconds`.
  void Advance(double seconds);

  SpheroReport Report() const;
  // Ground truth, for tests and pictures: arena-frame metres.
  double true_x() const { return x_; }
  double true_y() const { return y_; }
  double speed() const { return speed_; }  // m/s
  double heading_degrees() const { return heading_; }
  const SpheroBoltParameters& parameters() const { return parameters_; }

 private:
  SpheroBoltParameters parameters_;
  Rng rng_;
  double x_, y_;                 // true position, arena frame, m
  double heading_;               // degrees, Sphero convention
  double speed_ = 0.0;           // m/s
  double commanded_speed_ = 0.0;
  double commanded_heading_;
  double drift_x_ = 0.0, drift_y_ = 0.0;  // accumulated odometry error, m
  double origin_x_ = 0.0, origin_y_ = 0.0;  // reported position at the last locator reset
  double distance_since_draw_ = 0.0;
};

}  // namespace comot
