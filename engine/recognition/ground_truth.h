// GroundTruth: the library-free judge of collective motion on a platform (issue 12). A transfer
// library cannot verify itself — the random-only Pioneer library gave f = 0.69–0.92 to behaviours
// that do not swarm — so every result that says "collective" says it by this measure too: from the
// robots' poses and velocities alone, with the platform's own thresholds (CollectiveCriteria in its
// description), never the configuration's radii, so no tuner can game it.
//
// Per frame it measures polarisation |Σ v/|v|| / N, the share of the swarm in the largest group of
// robots linked within link_length (the Rater's global measures at the platform's link), the mean
// nearest-neighbour distance in body lengths (a pile-up is not a flock), the mean speed (a parked
// swarm is not one either) and the share of robots in contact with another. A window is collective
// when the means of its frames pass every threshold; a behaviour when at least min_window_share of
// its windows after the transient are.
#pragma once

#include <span>
#include <vector>

#include "engine/common/status.h"
#include "engine/platform/platform_description.h"
#include "engine/platform/swarm_platform.h"
#include "engine/recognition/rater.h"

namespace comot {

// Measures of one frame, or their mean over frames.
struct SwarmOrder {
  double polarisation = 0.0;
  double largest_group = 0.0;    // share of the swarm
  double spacing_bodies = 0.0;   // mean nearest-neighbour distance / body length
  double speed = 0.0;            // mean speed, speed unit
  double contact_share = 0.0;    // share of robots nearer than contact_distance to another
};

struct WindowVerdict {
  SwarmOrder mean;
  bool collective = false;
};

struct BehaviourVerdict {
  std::vector<WindowVerdict> windows;  // the judged windows, after the transient
  // windows[i] is the trajectory's window first_window + i (of ticks_per_window frames each): the
  // ones before it fall in the transient.
  size_t first_window = 0;
  int collective_windows = 0;
  SwarmOrder mean;                     // over the judged windows
  bool collective = false;

  double collective_share() const {
    return windows.empty() ? 0.0 : static_cast<double>(collective_windows) / static_cast<double>(windows.size());
  }
};

class GroundTruth {
 public:
  // FAILED_PRECONDITION when the platform describes no criteria (data/platforms.json has them for
  // the Pioneer and the Sphero; a platform created without "collective" has none).
  static Result<GroundTruth> For(const PlatformDescription& platform);

  SwarmOrder Measure(const SwarmFrame& frame);
  // The window of `frames` (any count ≥ 1).
  WindowVerdict JudgeWindow(std::span<const TrajectoryFrame> frames);
  // Cuts the trajectory into windows of `ticks_per_window` frames (a shorter tail is dropped) and
  // judges those that start after the transient. A run shorter than the transient plus one window
  // has no judged windows and is not collective.
  BehaviourVerdict JudgeBehaviour(const Trajectory& trajectory, int ticks_per_window = kTicksPerWindow);
  // The shortest run that gets one judged window: the transient plus one window.
  double ShortestJudgedRunSeconds(double tick_seconds) const {
    return criteria_.transient_seconds + kTicksPerWindow * tick_seconds;
  }

  static constexpr int kTicksPerWindow = 10;  // the telemetry window the knowledge base judges

  const CollectiveCriteria& criteria() const { return criteria_; }

 private:
  GroundTruth(const CollectiveCriteria& criteria, double body_length);

  CollectiveCriteria criteria_;
  double body_length_;
  Rater rater_;
};

}  // namespace comot
