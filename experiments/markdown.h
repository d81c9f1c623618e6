// Markdown pieces both reports write (docs/results.md, docs/outcomes.md): a value over seeds as
// "mean ± sd", and a table whose cells may hold '|'.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace comot::experiments {

// `value` with `decimals` digits after the point.
std::string MarkdownFixed(double value, int decimals);

// Values over seeds (or presets × seeds): mean ± sample standard deviation.
class Sample {
 public:
  void Add(double v) { values_.push_back(v); }
  bool empty() const { return values_.empty(); }
  double Mean() const {
    double sum = 0.0;
    for (double v : values_) sum += v;
    return empty() ? 0.0 : sum / static_cast<double>(values_.size());
  }
  double Sd() const {
    if (values_.size() < 2) return 0.0;
    const double m = Mean();
    double ss = 0.0;
    for (double v : values_) ss += (v - m) * (v - m);
    return std::sqrt(ss / static_cast<double>(values_.size() - 1));
  }
  double Min() const { return empty() ? 0.0 : *std::min_element(values_.begin(), values_.end()); }
  double Max() const { return empty() ? 0.0 : *std::max_element(values_.begin(), values_.end()); }
  // "m ± sd", values multiplied by `scale` first (e.g. 100 for percentages).
  std::string Show(int decimals, double scale = 1.0) const {
    return MarkdownFixed(scale * Mean(), decimals) + " ± " + MarkdownFixed(scale * Sd(), decimals);
  }

 private:
  std::vector<double> values_;
};

class MdTable {
 public:
  explicit MdTable(std::vector<std::string> header) : header_(std::move(header)) {}
  void Add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  std::string Render() const {
    std::string out = Row(header_) + "|";
    for (size_t i = 0; i < header_.size(); ++i) out += "---|";
    out += "\n";
    for (const auto& r : rows_) out += Row(r);
    return out + "\n";
  }

 private:
  static std::string Row(const std::vector<std::string>& cells) {
    std::string out = "|";
    for (const std::string& c : cells) {
      std::string escaped;  // feature names such as |A| would end the cell
      for (char ch : c) escaped += ch == '|' ? std::string("\\|") : std::string(1, ch);
      out += " " + escaped + " |";
    }
    return out + "\n";
  }
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

}  // namespace comot::experiments
