// NeighbourGrid: a uniform grid for fixed-radius neighbour queries in O(N) per frame. Every agent
// within `cell_size` of a point lies in the 3 × 3 block of cells around it.
#pragma once

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

namespace comot {

class NeighbourGrid {
 public:
  // Bins the points. The grid spans their bounding box, so any coordinate frame works (boid arenas
  // start at 0, robot locators are centred on the start pose). `cell_size` must be ≥ the largest radius
  // that will be queried; it is raised so the grid never has more than ~2 cells per point.
  void Build(std::span<const double> x, std::span<const double> y, double cell_size);

  // Calls visit(first, last) for up to three ranges of cell-sorted slots holding every point in the
  // cells around (px, py): a superset of the points within the cell size, which callers filter by
  // distance. Slot k holds point order()[k]; contiguous ranges let the caller's loop vectorise.
  template <typename Visit>
  void ForEachCandidateRange(double px, double py, Visit&& visit) const {
    const int cx = CellX(px);
    const int cy = CellY(py);
    const int y_end = std::min(rows_ - 1, cy + 1);
    const int x_end = std::min(columns_ - 1, cx + 1);
    for (int gy = std::max(0, cy - 1); gy <= y_end; ++gy) {
      const int row = gy * columns_;
      visit(cell_start_[row + std::max(0, cx - 1)], cell_start_[row + x_end + 1]);
    }
  }

  // Calls visit(j) for every candidate point j (original index) around (px, py).
  template <typename Visit>
  void ForEachCandidate(double px, double py, Visit&& visit) const {
    ForEachCandidateRange(px, py, [&](int first, int last) {
      for (int k = first; k < last; ++k) visit(order_[k]);
    });
  }

  // Point index held by each cell-sorted slot.
  const std::vector<int>& order() const { return order_; }

 private:
  int CellX(double px) const {
    return std::clamp(static_cast<int>((px - min_x_) * inverse_cell_), 0, columns_ - 1);
  }
  int CellY(double py) const {
    return std::clamp(static_cast<int>((py - min_y_) * inverse_cell_), 0, rows_ - 1);
  }

  double min_x_ = 0.0;
  double min_y_ = 0.0;
  double inverse_cell_ = 1.0;
  int columns_ = 1;
  int rows_ = 1;
  std::vector<int> cell_of_;     // per point
  std::vector<int> cell_start_;  // prefix sums, rows_ * columns_ + 1 entries
  std::vector<int> cursor_;      // per cell, the next free slot of order_ while binning
  std::vector<int> order_;       // point indices sorted by cell (row-major, so a row of cells is contiguous)
};

}  // namespace comot
