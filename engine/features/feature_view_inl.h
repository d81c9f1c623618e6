// Template body of ProjectRow (feature_view.h): inline because it runs once per agent and tick.
#pragma once

#include <cmath>

namespace comot {

template <typename In, typename Out>
void ProjectRow(FeatureView view, const In* raw, Out* out) {
  if (view == FeatureView::kRaw12) {
    for (int k = 0; k < kRawFeatureCount; ++k) out[k] = static_cast<Out>(raw[k]);
    return;
  }
  const double vx = raw[kVx], vy = raw[kVy], ax = raw[kAx], ay = raw[kAy];
  const double speed = std::sqrt(vx * vx + vy * vy);
  const double align = std::sqrt(ax * ax + ay * ay);
  const double denominator = speed * align;
  out[0] = static_cast<Out>(speed);
  out[1] = static_cast<Out>(align);
  out[2] = static_cast<Out>(denominator > 0.0 ? (vx * ax + vy * ay) / denominator : 0.0);
  out[3] = static_cast<Out>(std::hypot(static_cast<double>(raw[kSx]), static_cast<double>(raw[kSy])));
  out[4] = static_cast<Out>(std::hypot(static_cast<double>(raw[kCx]), static_cast<double>(raw[kCy])));
  out[5] = static_cast<Out>(raw[kNAC]);
  out[6] = static_cast<Out>(raw[kNS]);
}

}  // namespace comot
