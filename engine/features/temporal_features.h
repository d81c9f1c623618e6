// Temporal state features: the 12 per-agent, per-tick features of the public swarm data set, computed
// by one implementation for boids and robots alike from positions, velocities and the current radii.
//
// Vector forms (DESIGN §3.1, as in the authors' lab's Sphero controller):
//   A = mean velocity of neighbours within Ra
//   C = centroid of neighbours within Rc − p
//   S = p − centroid of neighbours within Rs
// each 0 when its neighbourhood is empty; nAC counts neighbours within max(Ra, Rc), nS within Rs.
// "Within" means distance ≤ radius; an agent is never its own neighbour.
#pragma once

#include <array>
#include <span>
#include <string_view>
#include <vector>

#include "engine/features/neighbour_grid.h"
#include "engine/platform/swarm_params.h"

namespace comot {

enum RawFeature : int { kX, kY, kVx, kVy, kAx, kAy, kSx, kSy, kCx, kCy, kNAC, kNS };
inline constexpr int kRawFeatureCount = 12;
inline constexpr std::array<std::string_view, kRawFeatureCount> kRawFeatureNames = {
    "x", "y", "vx", "vy", "ax", "ay", "sx", "sy", "cx", "cy", "nAC", "nS"};

// One frame of a swarm: structure of arrays, in platform units.
struct SwarmFrame {
  std::vector<double> x, y, vx, vy;

  size_t size() const { return x.size(); }
  void Resize(size_t n) {
    x.resize(n);
    y.resize(n);
    vx.resize(n);
    vy.resize(n);
  }
};

struct NeighbourRadii {
  double separation = 0.0;  // Rs
  double cohesion = 0.0;    // Rc
  double alignment = 0.0;   // Ra
};
NeighbourRadii RadiiOf(const SwarmParams& params);

// What an agent's neighbourhoods add up to, the agent itself excluded: counts within max(Ra, Rc)
// (nac), Ra, Rc and Rs, the neighbours' summed velocities within Ra (a), and their summed offsets
// from the agent within Rc (c) and Rs (s).
struct NeighbourSums {
  double nac = 0, na = 0, nc = 0, ns = 0;
  double ax = 0, ay = 0, cx = 0, cy = 0, sx = 0, sy = 0;
};

// The agent's row of the 12 features from its state and its sums (DESIGN §3.1: A the mean velocity,
// C centroid − p, S p − centroid, each 0 for an empty neighbourhood).
void WriteFeatureRow(const NeighbourSums& sums, double px, double py, double vx, double vy, double* row);

// Keeps its neighbour grid between calls so steady-state computation does not allocate.
class FeatureExtractor {
 public:
  // Writes frame.size() rows of kRawFeatureCount features (row-major) to `out`, resizing it.
  void Compute(const SwarmFrame& frame, const NeighbourRadii& radii, std::vector<double>* out);

 private:
  NeighbourGrid grid_;
  SwarmFrame sorted_;  // the frame in the grid's slot order
};

}  // namespace comot
