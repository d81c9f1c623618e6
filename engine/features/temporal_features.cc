#include "engine/features/temporal_features.h"

#include <algorithm>
#include <cstring>

namespace comot {
namespace {

struct SquaredRadii {
  double separation, cohesion, alignment, alignment_or_cohesion;
};

// GCC/Clang vector extensions: two doubles at a time (SSE2, the x86-64 baseline).
using Lanes = double __attribute__((vector_size(16)));
using LaneMask = long long __attribute__((vector_size(16)));

Lanes Load(const double* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

double Sum(Lanes v) { return v[0] + v[1]; }

// Branch-free sums over contiguous slots, two candidates per step, then the remainder one by one.
// Floating-point sums are not reassociated by the compiler, so the lanes are explicit.
void AccumulateRange(const SwarmFrame& frame, int first, int last, double px, double py,
                     const SquaredRadii& r, NeighbourSums& out) {
  const double* x = frame.x.data();
  const double* y = frame.y.data();
  const double* vx = frame.vx.data();
  const double* vy = frame.vy.data();
  const LaneMask one_bits = (LaneMask)(Lanes{1.0, 1.0});
  auto inside = [&](Lanes d2, double radius2) {
    const Lanes limit = {radius2, radius2};
    return (Lanes)((d2 <= limit) & one_bits);
  };
  Lanes nac{}, na{}, nc{}, ns{}, ax{}, ay{}, cx{}, cy{}, sx{}, sy{};
  const Lanes px2 = {px, px};
  const Lanes py2 = {py, py};
  int k = first;
  for (; k + 2 <= last; k += 2) {
    const Lanes dx = Load(x + k) - px2;
    const Lanes dy = Load(y + k) - py2;
    const Lanes d2 = dx * dx + dy * dy;
    const Lanes in_a = inside(d2, r.alignment);
    const Lanes in_c = inside(d2, r.cohesion);
    const Lanes in_s = inside(d2, r.separation);
    nac += inside(d2, r.alignment_or_cohesion);
    na += in_a;
    ax += in_a * Load(vx + k);
    ay += in_a * Load(vy + k);
    nc += in_c;
    cx += in_c * dx;
    cy += in_c * dy;
    ns += in_s;
    sx += in_s * dx;
    sy += in_s * dy;
  }
  double tail[10] = {};
  for (; k < last; ++k) {
    const double dx = x[k] - px;
    const double dy = y[k] - py;
    const double d2 = dx * dx + dy * dy;
    const double in_a = d2 <= r.alignment ? 1.0 : 0.0;
    const double in_c = d2 <= r.cohesion ? 1.0 : 0.0;
    const double in_s = d2 <= r.separation ? 1.0 : 0.0;
    tail[0] += d2 <= r.alignment_or_cohesion ? 1.0 : 0.0;
    tail[1] += in_a;
    tail[2] += in_a * vx[k];
    tail[3] += in_a * vy[k];
    tail[4] += in_c;
    tail[5] += in_c * dx;
    tail[6] += in_c * dy;
    tail[7] += in_s;
    tail[8] += in_s * dx;
    tail[9] += in_s * dy;
  }
  out.nac += Sum(nac) + tail[0];
  out.na += Sum(na) + tail[1];
  out.ax += Sum(ax) + tail[2];
  out.ay += Sum(ay) + tail[3];
  out.nc += Sum(nc) + tail[4];
  out.cx += Sum(cx) + tail[5];
  out.cy += Sum(cy) + tail[6];
  out.ns += Sum(ns) + tail[7];
  out.sx += Sum(sx) + tail[8];
  out.sy += Sum(sy) + tail[9];
}

}  // namespace

NeighbourRadii RadiiOf(const SwarmParams& params) {
  return {params[Param::kRs], params[Param::kRc], params[Param::kRa]};
}

void FeatureExtractor::Compute(const SwarmFrame& frame, const NeighbourRadii& radii,
                               std::vector<double>* out) {
  const size_t n = frame.size();
  out->resize(n * kRawFeatureCount);
  const double max_radius = std::max({radii.separation, radii.cohesion, radii.alignment});
  grid_.Build(frame.x, frame.y, max_radius);

  const SquaredRadii squared{radii.separation * radii.separation, radii.cohesion * radii.cohesion,
                             radii.alignment * radii.alignment,
                             std::max(radii.alignment, radii.cohesion) *
                                 std::max(radii.alignment, radii.cohesion)};
  const std::vector<int>& order = grid_.order();
  sorted_.Resize(n);
  for (size_t k = 0; k < n; ++k) {
    const int i = order[k];
    sorted_.x[k] = frame.x[i];
    sorted_.y[k] = frame.y[i];
    sorted_.vx[k] = frame.vx[i];
    sorted_.vy[k] = frame.vy[i];
  }
  const double* x = sorted_.x.data();
  const double* y = sorted_.y.data();
  const double* vx = sorted_.vx.data();
  const double* vy = sorted_.vy.data();

  for (size_t slot = 0; slot < n; ++slot) {
    const double px = x[slot];
    const double py = y[slot];
    // The agent itself is among its candidates at distance 0, inside every radius; it is taken out
    // afterwards.
    NeighbourSums sums;
    grid_.ForEachCandidateRange(px, py, [&](int first, int last) {
      AccumulateRange(sorted_, first, last, px, py, squared, sums);
    });
    // Remove the agent itself (its offsets dx, dy are exactly zero).
    sums.nac -= 1.0;
    sums.na -= 1.0;
    sums.nc -= 1.0;
    sums.ns -= 1.0;
    sums.ax -= vx[slot];
    sums.ay -= vy[slot];
    WriteFeatureRow(sums, px, py, vx[slot], vy[slot], out->data() + static_cast<size_t>(order[slot]) * kRawFeatureCount);
  }
}

void WriteFeatureRow(const NeighbourSums& sums, double px, double py, double vx, double vy, double* row) {
  row[kX] = px;
  row[kY] = py;
  row[kVx] = vx;
  row[kVy] = vy;
  // Offsets are summed relative to p, so centroid − p is their mean and p − centroid its negation.
  row[kAx] = sums.na > 0 ? sums.ax / sums.na : 0.0;
  row[kAy] = sums.na > 0 ? sums.ay / sums.na : 0.0;
  row[kSx] = sums.ns > 0 ? -sums.sx / sums.ns : 0.0;
  row[kSy] = sums.ns > 0 ? -sums.sy / sums.ns : 0.0;
  row[kCx] = sums.nc > 0 ? sums.cx / sums.nc : 0.0;
  row[kCy] = sums.nc > 0 ? sums.cy / sums.nc : 0.0;
  row[kNAC] = sums.nac;
  row[kNS] = sums.ns;
}

}  // namespace comot
