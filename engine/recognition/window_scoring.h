// Scoring a running boid swarm window by window: the rater's verdict (ground truth in boid space)
// beside the knowledge base's structured fraction and the reward it implies.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "engine/boids/boid_simulator.h"
#include "engine/recognition/knowledge_base.h"
#include "engine/recognition/rater.h"

namespace comot {

struct WindowScore {
  int64_t start_tick = 0;
  SwarmMeasures measures;       // rater's window means
  bool rater_structured = false;
  double structured_fraction = 0.0;  // knowledge base: share of agent-rows classified structured
  double reward = 0.0;               // Reward(structured_fraction)
};

// Called with every frame the window scored, before the tick that moves it.
using FrameObserver = std::function<void(const SwarmFrame& frame, int64_t tick)>;

// Continues `sim` for one window of `ticks` ticks and scores it.
WindowScore ScoreWindow(BoidSimulator& sim, const KnowledgeBase& kb, Rater& rater, int ticks,
                        const FrameObserver& observer = {});

// `windows` consecutive windows.
std::vector<WindowScore> ScoreWindows(BoidSimulator& sim, const KnowledgeBase& kb, Rater& rater,
                                      int windows, int ticks, const FrameObserver& observer = {});

// An episode of scored windows summed up: the cumulative reward is what the paper reads ([250, 500]
// = likely collective); the rater's share of structured windows is the knowledge-base-free check.
struct EpisodeSummary {
  int windows = 0;
  double cumulative_reward = 0.0;
  int rater_structured_windows = 0;
  double mean_structured_fraction = 0.0;

  double rater_structured_share() const {
    return windows > 0 ? static_cast<double>(rater_structured_windows) / windows : 0.0;
  }
};
EpisodeSummary Summarise(const std::vector<WindowScore>& scores);

}  // namespace comot
