#include "engine/recognition/uci_csv.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

namespace comot {
namespace {

constexpr std::string_view kUciFeatureNames[kRawFeatureCount] = {
    "x", "y", "xVel", "yVel", "xA", "yA", "xS", "yS", "xC", "yC", "nAC", "nS"};

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

bool ParseNumber(std::string_view field, double& value) {
  field = Trim(field);
  if (!field.empty() && field.front() == '+') field.remove_prefix(1);
  if (field.empty()) return false;
  const auto [end, error] = std::from_chars(field.data(), field.data() + field.size(), value);
  return error == std::errc() && end == field.data() + field.size();
}

Status LineError(int64_t line, size_t column, const std::string& what) {
  return Status::InvalidArgument("line " + std::to_string(line) + ", column " +
                                 std::to_string(column) + ": " + what);
}

}  // namespace

Status WriteUciCsv(const LabelledDataset& data, std::ostream& out) {
  if (data.agents <= 0) return Status::InvalidArgument("the data set has no agents");
  std::string line;
  for (int a = 1; a <= data.agents; ++a) {
    for (std::string_view name : kUciFeatureNames) {
      line += name;
      line += std::to_string(a);
      line += ',';
    }
  }
  line += "Class\n";
  out << line;
  char buffer[32];
  for (size_t w = 0; w < data.windows.size(); ++w) {
    const float* values = data.window_rows(w);
    for (int t = 0; t < data.ticks_per_window; ++t) {
      line.clear();
      for (int k = 0; k < data.agents * kRawFeatureCount; ++k) {
        const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, *values++);
        line.append(buffer, end);
        line += ',';
      }
      line += data.windows[w].label ? "1\n" : "0\n";
      out << line;
    }
  }
  if (!out) return Status::Internal("writing the CSV failed");
  return Status::Ok();
}

Result<LabelledDataset> ReadUciCsv(std::istream& in, int agents) {
  if (agents <= 0) return Status::InvalidArgument("agents must be positive");
  const size_t expected_columns = static_cast<size_t>(agents) * kRawFeatureCount + 1;
  LabelledDataset data;
  data.agents = agents;
  data.ticks_per_window = 1;
  std::string line;
  int64_t line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    std::string_view rest = line;
    if (Trim(rest).empty()) continue;
    size_t column = 0;
    const size_t row_start = data.features.size();
    bool header = false;
    while (true) {
      const size_t comma = rest.find(',');
      const std::string_view field = rest.substr(0, comma);
      ++column;
      if (column > expected_columns) {
        data.features.resize(row_start);
        return LineError(line_number, column,
                         "too many columns (expected " + std::to_string(expected_columns) + ": " +
                             std::to_string(agents) + " agents x 12 features + class)");
      }
      double value = 0.0;
      if (!ParseNumber(field, value)) {
        if (column == 1 && data.windows.empty() && !header && row_start == 0 &&
            line_number == 1) {
          header = true;  // first line with a name in its first field: a header
        }
        if (!header) {
          return LineError(line_number, column,
                           "'" + std::string(Trim(field)) + "' is not a number");
        }
      } else if (!header) {
        if (!std::isfinite(value)) {
          return LineError(line_number, column, "value is not finite");
        }
        // Features are kept as float32: casting a value beyond its range is undefined behaviour
        // (in practice infinity, which WriteUciCsv writes and this reader then refuses).
        if (std::fabs(value) > std::numeric_limits<float>::max()) {
          return LineError(line_number, column, "value is beyond the float32 range");
        }
        if (column == expected_columns) {
          if (value != 0.0 && value != 1.0) {
            return LineError(line_number, column,
                             "class must be 0 or 1, got '" + std::string(Trim(field)) + "'");
          }
          WindowRecord record;
          record.label = static_cast<uint8_t>(value);
          data.windows.push_back(record);
        } else {
          data.features.push_back(static_cast<float>(value));
        }
      }
      if (comma == std::string_view::npos) break;
      rest.remove_prefix(comma + 1);
    }
    if (column != expected_columns) {
      return LineError(line_number, column,
                       "expected " + std::to_string(expected_columns) + " columns (" +
                           std::to_string(agents) + " agents x 12 features + class), found " +
                           std::to_string(column));
    }
  }
  if (in.bad()) return Status::Internal("reading the CSV failed");
  if (data.windows.empty()) return Status::InvalidArgument("the CSV holds no data rows");
  return data;
}

}  // namespace comot
