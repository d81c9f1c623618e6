#include "robot_gateways/sphero/sphero_bolt_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace comot {
namespace {

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;
// Odometry error is drawn every this many metres travelled (small against the 50 cm wall look-ahead).
constexpr double kDriftStep = 0.01;

// Signed shortest turn from `from` to `to`, in (−180, 180].
double TurnBetween(double from, double to) {
  double turn = WrapDegrees(to - from);
  if (turn > 180.0) turn -= 360.0;
  return turn;
}

}  // namespace

double WrapDegrees(double degrees) {
  const double wrapped = std::fmod(degrees, 360.0);
  return wrapped < 0.0 ? wrapped + 360.0 : wrapped;
}

SpheroBoltModel::SpheroBoltModel(double x, double y, double heading_degrees, SpheroBoltParameters parameters,
                                 uint64_t seed)
    : parameters_(parameters), rng_(seed), x_(x), y_(y), heading_(WrapDegrees(heading_degrees)),
      commanded_heading_(heading_) {}

void SpheroBoltModel::DriveWithHeading(int speed, int heading_degrees) {
  commanded_speed_ = std::clamp(speed, 0, 255) / 255.0 * parameters_.top_speed;
  commanded_heading_ = WrapDegrees(heading_degrees);
}

void SpheroBoltModel::ResetLocator() {
  origin_x_ = x_ + drift_x_;
  origin_y_ = y_ + drift_y_;
}

void SpheroBoltModel::Advance(double seconds) {
  const double speed_gain = 1.0 - std::exp(-seconds / parameters_.speed_time_constant);
  const double heading_gain = 1.0 - std::exp(-seconds / parameters_.heading_time_constant);
  speed_ += (commanded_speed_ - speed_) * speed_gain;
  heading_ = WrapDegrees(heading_ + TurnBetween(heading_, commanded_heading_) * heading_gain);
  const double distance = speed_ * seconds;
  x_ += distance * std::sin(heading_ * kRadiansPerDegree);
  y_ += distance * std::cos(heading_ * kRadiansPerDegree);
  // Variance grows linearly with distance: one draw of variance drift²·step per kDriftStep metres.
  distance_since_draw_ += distance;
  const double step_sd = parameters_.drift_per_metre * std::sqrt(kDriftStep);
  while (distance_since_draw_ >= kDriftStep) {
    drift_x_ += step_sd * rng_.Normal();
    drift_y_ += step_sd * rng_.Normal();
    distance_since_draw_ -= kDriftStep;
  }
}

SpheroReport SpheroBoltModel::Report() const {
  SpheroReport report;
  report.yaw_degrees = heading_;
  report.x = x_ + drift_x_ - origin_x_;
  report.y = y_ + drift_y_ - origin_y_;
  report.vx = speed_ * std::sin(heading_ * kRadiansPerDegree);
  report.vy = speed_ * std::cos(heading_ * kRadiansPerDegree);
  return report;
}

}  // namespace comot
