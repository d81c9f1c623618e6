// Minimal SVG charts for the reports comotctl writes (learning curves, bar comparisons). No Debian
// library draws SVG from C++ without pulling in a toolkit, and the charts need only axes, lines,
// bars and labels.
#pragma once

#include <string>
#include <vector>

namespace comot::cli {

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

}  // namespace comot::cli
