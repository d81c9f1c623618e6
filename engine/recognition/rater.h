// Rater: the built-in labeller of boid swarms that stands in for the paper's human survey.
//
// Two definitions (DESIGN §3.3), the choice recorded in every artefact:
//  - local (default): an agent is flocking when ≥ min_neighbours agents lie within link_distance and
//    its heading agrees with their mean heading (cosine ≥ min_heading_cosine); a window is structured
//    when the mean share of flocking agents is ≥ min_flocking_share. Several coherent flocks count,
//    as they would to a person watching.
//  - global: polarisation |Σ v/|v|| / N ≥ min_polarisation and the largest connected group (agents
//    linked within link_distance) holds ≥ min_largest_group of the swarm.
// Besides the window verdict the rater gives a verdict per agent — local: the agent is flocking;
// global: it belongs to the largest group and heads within min_polarisation (as a cosine) of the
// swarm's mean heading. A knowledge base trained on these agent verdicts estimates the share of
// agents taking part, which is what the window verdict thresholds.
// The rater works in boid space only; robots are judged by the knowledge base on transferred features.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include "engine/features/neighbour_grid.h"
#include "engine/features/temporal_features.h"

namespace comot {

enum class RaterKind { kLocal, kGlobal };
std::string_view RaterName(RaterKind kind);  // "local" / "global"
std::optional<RaterKind> RaterFromName(std::string_view name);

struct RaterConfig {
  RaterKind kind = RaterKind::kLocal;
  double link_distance = 50.0;  // boid units
  int min_neighbours = 3;
  double min_heading_cosine = 0.9;
  double min_flocking_share = 0.5;
  double min_polarisation = 0.8;
  double min_largest_group = 0.8;
};

// What the rater measures on one frame, or the mean over a window's frames.
struct SwarmMeasures {
  double flocking_share = 0.0;  // share of agents flocking (local definition)
  double polarisation = 0.0;
  double largest_group = 0.0;   // share of agents in the largest linked group
};

class Rater {
 public:
  explicit Rater(RaterConfig config = {}) : config_(config) {}

  // Measures one frame; if `agent_verdicts` is given it receives one 0/1 verdict per agent.
  SwarmMeasures Measure(const SwarmFrame& frame, std::vector<uint8_t>* agent_verdicts = nullptr);
  // The verdict on a window from the mean of its frames' measures.
  bool Structured(const SwarmMeasures& window_mean) const;
  const RaterConfig& config() const { return config_; }

 private:
  RaterConfig config_;
  NeighbourGrid grid_;
  std::vector<int> group_parent_;
  std::vector<int> group_size_;
  std::vector<uint8_t> flocking_;
};

// Accumulates frame measures into a window mean.
class WindowMeasures {
 public:
  void Add(const SwarmMeasures& frame);
  SwarmMeasures Mean() const;
  int frames() const { return frames_; }

 private:
  SwarmMeasures sum_;
  int frames_ = 0;
};

}  // namespace comot
