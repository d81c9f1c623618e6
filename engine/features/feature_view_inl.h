// Template body of ProjectRow (feature_view.h): inline because it runs once per agent and tick.
#pragma once

#include <cmath>

namespace comot {
namespace internal {

inline double Cosine(double ax, double ay, double bx, double by) {
  const double norms = std::sqrt((ax * ax + ay * ay) * (bx * bx + by * by));
  return norms > 0.0 ? (ax * bx + ay * by) / norms : 0.0;  // 0 when either vector is zero
}

}  // namespace internal

template <typename In, typename Out>
void ProjectRow(FeatureView view, const In* raw, Out* out) {
  if (view == FeatureView::kRaw12) {
    for (int k = 0; k < kRawFeatureCount; ++k) out[k] = static_cast<Out>(raw[k]);
    return;
  }
  const double vx = raw[kVx], vy = raw[kVy], ax = raw[kAx], ay = raw[kAy];
  const double sx = raw[kSx], sy = raw[kSy], cx = raw[kCx], cy = raw[kCy];
  const double nac = raw[kNAC], ns = raw[kNS];
  const double speed = std::sqrt(vx * vx + vy * vy);
  const double align = std::sqrt(ax * ax + ay * ay);
  out[0] = static_cast<Out>(speed);
  out[1] = static_cast<Out>(align);
  out[2] = static_cast<Out>(internal::Cosine(vx, vy, ax, ay));
  out[3] = static_cast<Out>(std::sqrt(sx * sx + sy * sy));
  out[4] = static_cast<Out>(std::sqrt(cx * cx + cy * cy));
  out[5] = static_cast<Out>(nac);
  out[6] = static_cast<Out>(ns);
  if (view == FeatureView::kRecognition7) return;
  out[7] = static_cast<Out>(speed > 0.0 ? align / speed : 0.0);
  out[8] = static_cast<Out>(nac > 0.0 ? ns / nac : 0.0);
  out[9] = static_cast<Out>(internal::Cosine(vx, vy, cx, cy));
  out[10] = static_cast<Out>(internal::Cosine(vx, vy, sx, sy));
}

}  // namespace comot
