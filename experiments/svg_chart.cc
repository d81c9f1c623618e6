#include "experiments/svg_chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace comot::experiments {
namespace {

constexpr double kWidth = 720, kHeight = 420;
constexpr double kLeft = 70, kRight = 20, kTop = 40, kBottom = 60;

std::string Number(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", v);
  return buffer;
}

// Three significant digits, for labels under small pictures.
std::string Short(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", v);
  return buffer;
}

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

std::string Text(double x, double y, const std::string& text, const std::string& extra = "") {
  return "<text x=\"" + Number(x) + "\" y=\"" + Number(y) + "\" " + extra + ">" + Escape(text) + "</text>\n";
}

// Round tick step giving about `count` ticks over [lo, hi].
double TickStep(double lo, double hi, int count) {
  const double raw = (hi - lo) / count;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (raw <= m * magnitude) return m * magnitude;
  }
  return 10.0 * magnitude;
}

std::string Header(const std::string& title) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Number(kWidth) + "\" height=\"" + Number(kHeight) +
         "\" font-family=\"sans-serif\" font-size=\"13\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n" +
         Text(kWidth / 2, 24, title, "text-anchor=\"middle\" font-size=\"16\" font-weight=\"bold\"");
}

// Axes with ticks for [x0, x1] × [y0, y1]; returns the SVG and fills the mapping functions' ranges.
std::string Axes(double x0, double x1, double y0, double y1, const std::string& x_label, const std::string& y_label,
                 bool x_ticks) {
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  std::string svg = "<rect x=\"" + Number(kLeft) + "\" y=\"" + Number(kTop) + "\" width=\"" + Number(plot_w) +
                    "\" height=\"" + Number(plot_h) + "\" fill=\"none\" stroke=\"#333\"/>\n";
  const double ystep = TickStep(y0, y1, 6);
  for (double v = std::ceil(y0 / ystep) * ystep; v <= y1 + 1e-9; v += ystep) {
    const double py = kTop + plot_h * (1.0 - (v - y0) / (y1 - y0));
    svg += "<line x1=\"" + Number(kLeft) + "\" x2=\"" + Number(kLeft + plot_w) + "\" y1=\"" + Number(py) + "\" y2=\"" +
           Number(py) + "\" stroke=\"#ddd\"/>\n";
    svg += Text(kLeft - 6, py + 4, Number(v), "text-anchor=\"end\"");
  }
  if (x_ticks) {
    const double xstep = TickStep(x0, x1, 8);
    for (double v = std::ceil(x0 / xstep) * xstep; v <= x1 + 1e-9; v += xstep) {
      const double px = kLeft + plot_w * (v - x0) / (x1 - x0);
      svg += Text(px, kTop + plot_h + 18, Number(v), "text-anchor=\"middle\"");
    }
  }
  svg += Text(kLeft + plot_w / 2, kHeight - 14, x_label, "text-anchor=\"middle\"");
  svg += Text(16, kTop + plot_h / 2, y_label,
              "text-anchor=\"middle\" transform=\"rotate(-90 16 " + Number(kTop + plot_h / 2) + ")\"");
  return svg;
}

}  // namespace

std::string LineChart(const std::string& title, const std::string& x_label, const std::string& y_label,
                      const std::vector<Series>& series) {
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const Series& s : series) {
    for (double v : s.x) x0 = std::min(x0, v), x1 = std::max(x1, v);
    for (double v : s.y) y0 = std::min(y0, v), y1 = std::max(y1, v);
  }
  if (x0 >= x1) x1 = x0 + 1;
  if (y0 >= y1) y1 = y0 + 1;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  std::string svg = Header(title) + Axes(x0, x1, y0, y1, x_label, y_label, true);
  double legend_y = kTop + 16;
  for (const Series& s : series) {
    std::string points;
    for (size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      points += Number(kLeft + plot_w * (s.x[i] - x0) / (x1 - x0)) + "," +
                Number(kTop + plot_h * (1.0 - (s.y[i] - y0) / (y1 - y0))) + " ";
    }
    svg += "<polyline fill=\"none\" stroke=\"" + s.colour + "\" stroke-width=\"1.5\" points=\"" + points + "\"/>\n";
    svg += "<line x1=\"" + Number(kLeft + 12) + "\" x2=\"" + Number(kLeft + 36) + "\" y1=\"" + Number(legend_y - 4) +
           "\" y2=\"" + Number(legend_y - 4) + "\" stroke=\"" + s.colour + "\" stroke-width=\"3\"/>\n";
    svg += Text(kLeft + 42, legend_y, s.name);
    legend_y += 18;
  }
  return svg + "</svg>\n";
}

std::string BarChart(const std::string& title, const std::string& y_label, const std::vector<Bar>& bars,
                     double max_value) {
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  std::string svg = Header(title) + Axes(0, 1, 0, max_value, "", y_label, false);
  const double slot = plot_w / std::max<double>(1.0, static_cast<double>(bars.size()));
  for (size_t i = 0; i < bars.size(); ++i) {
    const double h = plot_h * std::clamp(bars[i].value / max_value, 0.0, 1.0);
    const double x = kLeft + slot * static_cast<double>(i) + slot * 0.2;
    svg += "<rect x=\"" + Number(x) + "\" y=\"" + Number(kTop + plot_h - h) + "\" width=\"" + Number(slot * 0.6) +
           "\" height=\"" + Number(h) + "\" fill=\"" + (i + 1 == bars.size() ? "#2b7bba" : "#9bb7d4") + "\"/>\n";
    svg += Text(x + slot * 0.3, kTop + plot_h - h - 6, bars[i].caption, "text-anchor=\"middle\"");
    svg += Text(x + slot * 0.3, kTop + plot_h + 18, bars[i].label, "text-anchor=\"middle\"");
  }
  return svg + "</svg>\n";
}

std::string TrajectoryChart(const std::string& title, const std::string& unit, double width, double height,
                            const std::vector<Path>& paths) {
  // A square-ish canvas with the arena to scale and a little room around it for overshoots.
  const double side = 520, margin = 50, pad = 0.08;
  const double span = std::max(width, height) * (1 + 2 * pad);
  const double scale = side / span;
  auto px = [&](double x) { return margin + (x + pad * std::max(width, height)) * scale; };
  auto py = [&](double y) { return margin + side - (y + pad * std::max(width, height)) * scale; };
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Number(side + 2 * margin + 140) +
                    "\" height=\"" + Number(side + 2 * margin) +
                    "\" font-family=\"sans-serif\" font-size=\"13\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n" +
                    Text((side + 2 * margin) / 2, 26, title, "text-anchor=\"middle\" font-size=\"16\" font-weight=\"bold\"");
  svg += "<rect x=\"" + Number(px(0)) + "\" y=\"" + Number(py(height)) + "\" width=\"" + Number(width * scale) +
         "\" height=\"" + Number(height * scale) + "\" fill=\"#f7f7f7\" stroke=\"#333\" stroke-width=\"2\"/>\n";
  svg += Text(px(width / 2), py(0) + 20, Number(width) + " " + unit, "text-anchor=\"middle\"");
  svg += Text(px(0) - 8, py(height / 2), Number(height) + " " + unit,
              "text-anchor=\"middle\" transform=\"rotate(-90 " + Number(px(0) - 8) + " " + Number(py(height / 2)) + ")\"");
  double legend_y = margin + 10;
  for (const Path& path : paths) {
    std::string points;
    for (size_t i = 0; i < path.x.size() && i < path.y.size(); ++i) points += Number(px(path.x[i])) + "," + Number(py(path.y[i])) + " ";
    svg += "<polyline fill=\"none\" stroke=\"" + path.colour + "\" stroke-width=\"1.2\" stroke-opacity=\"0.85\" points=\"" + points + "\"/>\n";
    if (!path.x.empty()) {
      svg += "<circle cx=\"" + Number(px(path.x.front())) + "\" cy=\"" + Number(py(path.y.front())) + "\" r=\"4\" fill=\"" + path.colour + "\"/>\n";
      const double ex = px(path.x.back()), ey = py(path.y.back());
      svg += "<polygon points=\"" + Number(ex) + "," + Number(ey - 6) + " " + Number(ex - 5) + "," + Number(ey + 4) + " " +
             Number(ex + 5) + "," + Number(ey + 4) + "\" fill=\"" + path.colour + "\" stroke=\"black\" stroke-width=\"0.5\"/>\n";
    }
    svg += "<line x1=\"" + Number(side + 2 * margin - 20) + "\" x2=\"" + Number(side + 2 * margin) + "\" y1=\"" + Number(legend_y - 4) +
           "\" y2=\"" + Number(legend_y - 4) + "\" stroke=\"" + path.colour + "\" stroke-width=\"3\"/>\n";
    svg += Text(side + 2 * margin + 6, legend_y, path.name);
    legend_y += 18;
  }
  svg += Text(side + 2 * margin - 20, legend_y + 10, "dot: start, triangle: end");
  return svg + "</svg>\n";
}

std::string HistogramGrid(const std::string& title, const std::vector<std::string>& column_names,
                          const std::vector<std::string>& row_names,
                          const std::vector<std::vector<HistogramCell>>& cells) {
  constexpr double left = 130, top = 64, cell_w = 130, cell_h = 56, gap_x = 14, gap_y = 26;
  const double width = left + static_cast<double>(column_names.size()) * (cell_w + gap_x) + 10;
  const double height = top + static_cast<double>(row_names.size()) * (cell_h + gap_y) + 10;
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Number(width) + "\" height=\"" +
                    Number(height) + "\" font-family=\"sans-serif\" font-size=\"12\">\n" +
                    "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n" +
                    Text(width / 2, 22, title, "text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\"");
  for (size_t c = 0; c < column_names.size(); ++c) {
    svg += Text(left + static_cast<double>(c) * (cell_w + gap_x) + cell_w / 2, top - 12, column_names[c],
                "text-anchor=\"middle\" font-weight=\"bold\"");
  }
  for (size_t r = 0; r < row_names.size() && r < cells.size(); ++r) {
    const double y = top + static_cast<double>(r) * (cell_h + gap_y);
    svg += Text(left - 8, y + cell_h / 2 + 4, row_names[r], "text-anchor=\"end\"");
    for (size_t c = 0; c < cells[r].size() && c < column_names.size(); ++c) {
      const HistogramCell& cell = cells[r][c];
      const double x = left + static_cast<double>(c) * (cell_w + gap_x);
      svg += "<rect x=\"" + Number(x) + "\" y=\"" + Number(y) + "\" width=\"" + Number(cell_w) + "\" height=\"" +
             Number(cell_h) + "\" fill=\"#fafafa\" stroke=\"#999\"/>\n";
      const double peak = cell.mass.empty() ? 0.0 : *std::max_element(cell.mass.begin(), cell.mass.end());
      const double bar_w = cell_w / std::max<double>(1.0, static_cast<double>(cell.mass.size()));
      for (size_t b = 0; peak > 0.0 && b < cell.mass.size(); ++b) {
        const double h = (cell_h - 2) * cell.mass[b] / peak;
        svg += "<rect x=\"" + Number(x + bar_w * static_cast<double>(b)) + "\" y=\"" + Number(y + cell_h - h) +
               "\" width=\"" + Number(bar_w) + "\" height=\"" + Number(h) + "\" fill=\"#2b7bba\"/>\n";
      }
      svg += Text(x, y + cell_h + 12, Short(cell.lo), "font-size=\"9\"");
      svg += Text(x + cell_w, y + cell_h + 12, Short(cell.hi), "font-size=\"9\" text-anchor=\"end\"");
    }
  }
  return svg + "</svg>\n";
}

std::string GroupedBarChart(const std::string& title, const std::string& y_label,
                            const std::vector<std::string>& groups, const std::vector<BarSeries>& series,
                            double y_min, double y_max) {
  constexpr double width = 980, height = 440, left = 70, right = 230, top = 40, bottom = 40;
  const double plot_w = width - left - right, plot_h = height - top - bottom;
  const auto py = [&](double v) { return top + plot_h * (1.0 - (std::clamp(v, y_min, y_max) - y_min) / (y_max - y_min)); };
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Number(width) + "\" height=\"" +
                    Number(height) + "\" font-family=\"sans-serif\" font-size=\"13\">\n" +
                    "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n" +
                    Text(left + plot_w / 2, 24, title, "text-anchor=\"middle\" font-size=\"15\" font-weight=\"bold\"");
  svg += "<rect x=\"" + Number(left) + "\" y=\"" + Number(top) + "\" width=\"" + Number(plot_w) + "\" height=\"" +
         Number(plot_h) + "\" fill=\"none\" stroke=\"#333\"/>\n";
  const double step = TickStep(y_min, y_max, 8);
  for (double v = std::ceil(y_min / step) * step; v <= y_max + 1e-9; v += step) {
    svg += "<line x1=\"" + Number(left) + "\" x2=\"" + Number(left + plot_w) + "\" y1=\"" + Number(py(v)) + "\" y2=\"" +
           Number(py(v)) + "\" stroke=\"" + (std::fabs(v) < 1e-9 ? "#333" : "#ddd") + "\"/>\n";
    svg += Text(left - 6, py(v) + 4, Number(v), "text-anchor=\"end\"");
  }
  svg += Text(16, top + plot_h / 2, y_label,
              "text-anchor=\"middle\" transform=\"rotate(-90 16 " + Number(top + plot_h / 2) + ")\"");
  const double slot = plot_w / std::max<double>(1.0, static_cast<double>(groups.size()));
  const double bar_w = slot * 0.8 / std::max<double>(1.0, static_cast<double>(series.size()));
  for (size_t g = 0; g < groups.size(); ++g) {
    const double x0 = left + slot * static_cast<double>(g) + slot * 0.1;
    svg += Text(left + slot * (static_cast<double>(g) + 0.5), top + plot_h + 18, groups[g], "text-anchor=\"middle\"");
    for (size_t s = 0; s < series.size(); ++s) {
      if (g >= series[s].values.size()) continue;
      const double v = series[s].values[g], x = x0 + bar_w * static_cast<double>(s);
      const double y_top = std::min(py(v), py(0)), h = std::fabs(py(v) - py(0));
      svg += "<rect x=\"" + Number(x) + "\" y=\"" + Number(y_top) + "\" width=\"" + Number(bar_w * 0.9) +
             "\" height=\"" + Number(h) + "\" fill=\"" + series[s].colour + "\"/>\n";
      if (g < series[s].errors.size() && series[s].errors[g] > 0) {
        const double e = series[s].errors[g], cx = x + bar_w * 0.45;
        svg += "<line x1=\"" + Number(cx) + "\" x2=\"" + Number(cx) + "\" y1=\"" + Number(py(v - e)) + "\" y2=\"" +
               Number(py(v + e)) + "\" stroke=\"#222\"/>\n";
      }
    }
  }
  double legend_y = top + 14;
  for (const BarSeries& s : series) {
    svg += "<rect x=\"" + Number(left + plot_w + 14) + "\" y=\"" + Number(legend_y - 10) +
           "\" width=\"14\" height=\"12\" fill=\"" + s.colour + "\"/>\n";
    svg += Text(left + plot_w + 34, legend_y, s.name, "font-size=\"12\"");
    legend_y += 18;
  }
  return svg + "</svg>\n";
}

}  // namespace comot::experiments
