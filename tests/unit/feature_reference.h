// Brute-force O(N²) reference of the 12 temporal features, written from the definition in
// DESIGN §3.1 independently of the grid-based implementation.
#pragma once

#include <algorithm>
#include <vector>

#include "engine/features/temporal_features.h"

namespace comot::testing {

inline std::vector<double> ReferenceFeatures(const SwarmFrame& f, const NeighbourRadii& r) {
  const size_t n = f.size();
  std::vector<double> out(n * kRawFeatureCount, 0.0);
  const double rac = std::max(r.alignment, r.cohesion);
  for (size_t i = 0; i < n; ++i) {
    double ax = 0, ay = 0, cx = 0, cy = 0, sx = 0, sy = 0;
    int na = 0, nc = 0, ns = 0, nac = 0;
    for (size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dx = f.x[j] - f.x[i], dy = f.y[j] - f.y[i];
      const double d2 = dx * dx + dy * dy;
      if (d2 <= rac * rac) ++nac;
      if (d2 <= r.alignment * r.alignment) { ax += f.vx[j]; ay += f.vy[j]; ++na; }
      if (d2 <= r.cohesion * r.cohesion) { cx += f.x[j]; cy += f.y[j]; ++nc; }
      if (d2 <= r.separation * r.separation) { sx += f.x[j]; sy += f.y[j]; ++ns; }
    }
    double* row = &out[i * kRawFeatureCount];
    row[kX] = f.x[i];
    row[kY] = f.y[i];
    row[kVx] = f.vx[i];
    row[kVy] = f.vy[i];
    if (na) { row[kAx] = ax / na; row[kAy] = ay / na; }
    if (ns) { row[kSx] = f.x[i] - sx / ns; row[kSy] = f.y[i] - sy / ns; }
    if (nc) { row[kCx] = cx / nc - f.x[i]; row[kCy] = cy / nc - f.y[i]; }
    row[kNAC] = nac;
    row[kNS] = ns;
  }
  return out;
}

}  // namespace comot::testing
