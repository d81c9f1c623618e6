#include "engine/features/neighbour_grid.h"

namespace comot {

void NeighbourGrid::Build(std::span<const double> x, std::span<const double> y, double cell_size) {
  const size_t n = x.size();
  double max_x = 0.0;
  double max_y = 0.0;
  min_x_ = min_y_ = 0.0;
  if (n > 0) {
    const auto [lo_x, hi_x] = std::minmax_element(x.begin(), x.end());
    const auto [lo_y, hi_y] = std::minmax_element(y.begin(), y.end());
    min_x_ = *lo_x;
    max_x = *hi_x;
    min_y_ = *lo_y;
    max_y = *hi_y;
  }
  const double extent_x = max_x - min_x_;
  const double extent_y = max_y - min_y_;
  // Cells finer than the spacing of the points only cost time in Build.
  const double sparse_cell = std::sqrt(extent_x * extent_y / (2.0 * static_cast<double>(n) + 1.0));
  const double cell = std::max({cell_size, sparse_cell, 1e-9});
  inverse_cell_ = 1.0 / cell;
  columns_ = static_cast<int>(extent_x * inverse_cell_) + 1;
  rows_ = static_cast<int>(extent_y * inverse_cell_) + 1;

  cell_start_.assign(static_cast<size_t>(rows_) * columns_ + 1, 0);
  cell_of_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const int cell_index = CellY(y[i]) * columns_ + CellX(x[i]);
    cell_of_[i] = cell_index;
    ++cell_start_[cell_index + 1];
  }
  for (size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  order_.resize(n);
  cursor_.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (size_t i = 0; i < n; ++i) order_[cursor_[cell_of_[i]]++] = static_cast<int>(i);
}

}  // namespace comot
