#include "engine/recognition/ground_truth.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace comot {
namespace {

RaterConfig GroupsAt(double link_length) {
  RaterConfig config;
  config.kind = RaterKind::kGlobal;
  config.link_distance = link_length;
  return config;
}

void Accumulate(SwarmOrder& sum, const SwarmOrder& x) {
  sum.polarisation += x.polarisation;
  sum.largest_group += x.largest_group;
  sum.spacing_bodies += x.spacing_bodies;
  sum.speed += x.speed;
  sum.contact_share += x.contact_share;
}

SwarmOrder Divided(SwarmOrder sum, double count) {
  if (count <= 0) return {};
  sum.polarisation /= count;
  sum.largest_group /= count;
  sum.spacing_bodies /= count;
  sum.speed /= count;
  sum.contact_share /= count;
  return sum;
}

}  // namespace

Result<GroundTruth> GroundTruth::For(const PlatformDescription& platform) {
  if (!platform.collective.described() || platform.physics.body_length <= 0) {
    return Status::FailedPrecondition("platform " + platform.name +
                                      " describes no collective criteria (its description needs \"physics\" "
                                      "with body_length and \"collective\" with link_length): no ground truth");
  }
  return GroundTruth(platform.collective, platform.physics.body_length);
}

GroundTruth::GroundTruth(const CollectiveCriteria& criteria, double body_length)
    : criteria_(criteria), body_length_(body_length), rater_(GroupsAt(criteria.link_length)) {}

SwarmOrder GroundTruth::Measure(const SwarmFrame& frame) {
  SwarmOrder order;
  const size_t n = frame.size();
  if (n == 0) return order;
  const SwarmMeasures groups = rater_.Measure(frame);
  order.polarisation = groups.polarisation;
  order.largest_group = groups.largest_group;
  // Robot swarms are small (3–8 here): all pairs.
  double spacing = 0.0, speed = 0.0;
  int in_contact = 0;
  for (size_t i = 0; i < n; ++i) {
    double nearest = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < n; ++j) {
      if (j != i) nearest = std::min(nearest, std::hypot(frame.x[j] - frame.x[i], frame.y[j] - frame.y[i]));
    }
    // A lone robot has no spacing to keep: it counts as none, so it never passes as a flock.
    spacing += std::isfinite(nearest) ? nearest : 0.0;
    in_contact += nearest < criteria_.contact_distance ? 1 : 0;
    speed += std::hypot(frame.vx[i], frame.vy[i]);
  }
  const double count = static_cast<double>(n);
  order.spacing_bodies = spacing / count / body_length_;
  order.speed = speed / count;
  order.contact_share = in_contact / count;
  return order;
}

WindowVerdict GroundTruth::JudgeWindow(std::span<const TrajectoryFrame> frames) {
  SwarmOrder sum;
  for (const TrajectoryFrame& f : frames) Accumulate(sum, Measure(f.swarm));
  WindowVerdict verdict;
  verdict.mean = Divided(sum, static_cast<double>(frames.size()));
  const SwarmOrder& m = verdict.mean;
  // A share that is exactly the threshold (3 of 3 robots) must pass despite rounding in the mean.
  constexpr double kSlack = 1e-9;
  verdict.collective = !frames.empty() && m.polarisation >= criteria_.min_polarisation - kSlack &&
                       m.largest_group >= criteria_.min_group_share - kSlack &&
                       m.spacing_bodies >= criteria_.min_spacing_bodies && m.speed >= criteria_.min_speed;
  return verdict;
}

BehaviourVerdict GroundTruth::JudgeBehaviour(const Trajectory& trajectory, int ticks_per_window) {
  BehaviourVerdict verdict;
  const std::vector<TrajectoryFrame>& frames = trajectory.frames;
  if (frames.empty() || ticks_per_window < 1) return verdict;
  const size_t size = static_cast<size_t>(ticks_per_window);
  SwarmOrder sum;
  for (size_t start = 0; start + size <= frames.size(); start += size) {
    // Times from the run's first report, so windows replayed from storage are judged alike.
    if (frames[start].seconds - frames.front().seconds < criteria_.transient_seconds - 1e-9) {
      ++verdict.first_window;
      continue;
    }
    verdict.windows.push_back(JudgeWindow(std::span(frames).subspan(start, size)));
    Accumulate(sum, verdict.windows.back().mean);
    verdict.collective_windows += verdict.windows.back().collective ? 1 : 0;
  }
  verdict.mean = Divided(sum, static_cast<double>(verdict.windows.size()));
  verdict.collective = !verdict.windows.empty() && verdict.collective_share() >= criteria_.min_window_share;
  return verdict;
}

}  // namespace comot
