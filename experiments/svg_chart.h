// Minimal SVG charts for the reports comotctl writes (learning curves, bar comparisons). No Debian
// library draws SVG from C++ without pulling in a toolkit, and the charts need only axes, lines,
// bars and labels.
#pragma once

#include <string>
#include <vector>

namespace comot::experiments {

struct Series {
  std::string name;
  std::string colour;  // any SVG colour
  std::vector<double> x, y;
};

// A line chart with labelled axes, ticks and a legend.
std::string LineChart(const std::string& title, const std::string& x_label, const std::string& y_label,
                      const std::vector<Series>& series);

struct Bar {
  std::string label;
  double value = 0.0;
  std::string caption;  // printed above the bar (e.g. "34 %")
};

// Vertical bars on a [0, max_value] axis.
std::string BarChart(const std::string& title, const std::string& y_label, const std::vector<Bar>& bars,
                     double max_value);

struct Path {
  std::string name;
  std::string colour;
  std::vector<double> x, y;
};

// Paths in an arena [0, width] × [0, height] drawn to scale, each with a start dot and an end
// triangle (like the paper's Fig. 11).
std::string TrajectoryChart(const std::string& title, const std::string& unit, double width, double height,
                            const std::vector<Path>& paths);

// One small histogram: the share of values in equal-width bins over [lo, hi].
struct HistogramCell {
  std::vector<double> mass;
  double lo = 0.0, hi = 0.0;
};

// A grid of small histograms (one row per feature, one column per data set, like the paper's
// Fig. 6–7); each cell has its own range, printed under it, so ranges can be compared too.
std::string HistogramGrid(const std::string& title, const std::vector<std::string>& column_names,
                          const std::vector<std::string>& row_names,
                          const std::vector<std::vector<HistogramCell>>& cells);

struct BarSeries {
  std::string name;
  std::string colour;
  std::vector<double> values;  // one per group
  std::vector<double> errors;  // ± whisker per group (empty: none)
};

// Bars grouped by category (e.g. one group per preset, one bar per method) on [y_min, y_max], which
// may include negative values; bars grow from zero.
std::string GroupedBarChart(const std::string& title, const std::string& y_label,
                            const std::vector<std::string>& groups, const std::vector<BarSeries>& series,
                            double y_min, double y_max);

}  // namespace comot::experiments
