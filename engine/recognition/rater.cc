#include "engine/recognition/rater.h"

#include <algorithm>
#include <cmath>

namespace comot {
namespace {

int FindRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

std::string_view RaterName(RaterKind kind) { return kind == RaterKind::kGlobal ? "global" : "local"; }

std::optional<RaterKind> RaterFromName(std::string_view name) {
  if (name == "local") return RaterKind::kLocal;
  if (name == "global") return RaterKind::kGlobal;
  return std::nullopt;
}

SwarmMeasures Rater::Measure(const SwarmFrame& frame, std::vector<uint8_t>* agent_verdicts) {
  const size_t n = frame.size();
  SwarmMeasures measures;
  if (n == 0) return measures;
  const double link2 = config_.link_distance * config_.link_distance;
  grid_.Build(frame.x, frame.y, config_.link_distance);
  group_parent_.resize(n);
  group_size_.assign(n, 1);
  flocking_.assign(n, 0);
  for (size_t i = 0; i < n; ++i) group_parent_[i] = static_cast<int>(i);

  auto unit = [&](size_t j, double& ux, double& uy) {
    const double speed = std::hypot(frame.vx[j], frame.vy[j]);
    ux = speed > 0.0 ? frame.vx[j] / speed : 0.0;
    uy = speed > 0.0 ? frame.vy[j] / speed : 0.0;
  };

  int flocking = 0;
  double sum_ux = 0.0, sum_uy = 0.0;
  for (size_t i = 0; i < n; ++i) {
    double ux = 0.0, uy = 0.0;
    unit(i, ux, uy);
    sum_ux += ux;
    sum_uy += uy;
    int neighbours = 0;
    double heading_x = 0.0, heading_y = 0.0;
    grid_.ForEachCandidate(frame.x[i], frame.y[i], [&](int j) {
      if (static_cast<size_t>(j) == i) return;
      const double dx = frame.x[j] - frame.x[i];
      const double dy = frame.y[j] - frame.y[i];
      if (dx * dx + dy * dy > link2) return;
      ++neighbours;
      double jx = 0.0, jy = 0.0;
      unit(j, jx, jy);
      heading_x += jx;
      heading_y += jy;
      if (static_cast<size_t>(j) > i) {
        int a = FindRoot(group_parent_, static_cast<int>(i));
        int b = FindRoot(group_parent_, j);
        if (a != b) {
          if (group_size_[a] < group_size_[b]) std::swap(a, b);
          group_parent_[b] = a;
          group_size_[a] += group_size_[b];
        }
      }
    });
    if (neighbours >= config_.min_neighbours) {
      const double norm = std::hypot(heading_x, heading_y);
      const double cosine = norm > 0.0 ? (ux * heading_x + uy * heading_y) / norm : 0.0;
      if (cosine >= config_.min_heading_cosine) {
        ++flocking;
        flocking_[i] = 1;
      }
    }
  }
  int largest = 0;
  int largest_root = 0;
  for (size_t i = 0; i < n; ++i) {
    if (group_parent_[i] == static_cast<int>(i) && group_size_[i] > largest) {
      largest = group_size_[i];
      largest_root = static_cast<int>(i);
    }
  }
  if (agent_verdicts) {
    agent_verdicts->resize(n);
    if (config_.kind == RaterKind::kLocal) {
      std::copy(flocking_.begin(), flocking_.end(), agent_verdicts->begin());
    } else {
      const double norm = std::hypot(sum_ux, sum_uy);
      for (size_t i = 0; i < n; ++i) {
        double ux = 0.0, uy = 0.0;
        unit(i, ux, uy);
        const double cosine = norm > 0.0 ? (ux * sum_ux + uy * sum_uy) / norm : 0.0;
        (*agent_verdicts)[i] = FindRoot(group_parent_, static_cast<int>(i)) == largest_root &&
                               cosine >= config_.min_polarisation;
      }
    }
  }
  const double count = static_cast<double>(n);
  measures.flocking_share = flocking / count;
  measures.polarisation = std::hypot(sum_ux, sum_uy) / count;
  measures.largest_group = largest / count;
  return measures;
}

bool Rater::Structured(const SwarmMeasures& window_mean) const {
  if (config_.kind == RaterKind::kLocal) {
    return window_mean.flocking_share >= config_.min_flocking_share;
  }
  return window_mean.polarisation >= config_.min_polarisation &&
         window_mean.largest_group >= config_.min_largest_group;
}

void WindowMeasures::Add(const SwarmMeasures& frame) {
  sum_.flocking_share += frame.flocking_share;
  sum_.polarisation += frame.polarisation;
  sum_.largest_group += frame.largest_group;
  ++frames_;
}

SwarmMeasures WindowMeasures::Mean() const {
  if (frames_ == 0) return {};
  const double k = frames_;
  return {sum_.flocking_share / k, sum_.polarisation / k, sum_.largest_group / k};
}

}  // namespace comot
