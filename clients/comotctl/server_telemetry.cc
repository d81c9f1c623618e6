#include "clients/comotctl/server_telemetry.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>

#include "clients/comotctl/server_values.h"

namespace comot::cli {
namespace {

constexpr int kColumns = 7;
constexpr const char* kColumnNames[kColumns] = {"seconds", "robot", "x", "y", "vx", "vy", "heading"};

std::vector<std::string_view> SplitFields(std::string_view line) {
  std::vector<std::string_view> fields;
  for (size_t start = 0;;) {
    const size_t comma = line.find(',', start);
    std::string_view field = line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    while (!field.empty() && field.front() == ' ') field.remove_prefix(1);
    while (!field.empty() && field.back() == ' ') field.remove_suffix(1);
    fields.push_back(field);
    if (comma == std::string_view::npos) return fields;
    start = comma + 1;
  }
}

std::string Where(size_t line, int column) {
  return "line " + std::to_string(line) + ", column " + std::to_string(column + 1) + " (" + kColumnNames[column] + ")";
}

Result<double> ParseNumber(std::string_view text, size_t line, int column) {
  double value = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    return Status::InvalidArgument(Where(line, column) + ": '" + std::string(text) + "' is not a finite number");
  }
  return value;
}

Result<int> ParseRobot(std::string_view text, size_t line) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || value < 1) {
    return Status::InvalidArgument(Where(line, 1) + ": '" + std::string(text) + "' is not a robot number (1, 2, ...)");
  }
  return value;
}

Status CheckHeader(std::string_view line) {
  const std::vector<std::string_view> fields = SplitFields(line);
  for (int c = 0; c < kColumns; ++c) {
    if (c >= static_cast<int>(fields.size()) || fields[c] != kColumnNames[c]) {
      return Status::InvalidArgument("line 1, column " + std::to_string(c + 1) + ": expected '" + kColumnNames[c] +
                                     "' (the header is " + kTrajectoryCsvHeader +
                                     ", as `comotctl platform run` writes it)");
    }
  }
  if (fields.size() > kColumns) {
    return Status::InvalidArgument("line 1, column 8: unexpected column (the header is " +
                                   std::string(kTrajectoryCsvHeader) + ")");
  }
  return Status::Ok();
}

// A frame must hold as many robots as the first one; `line` is the frame's last row.
Status CheckComplete(const std::vector<v1::Frame>& frames, size_t line) {
  if (frames.size() < 2 || frames.back().robots_size() == frames.front().robots_size()) return Status::Ok();
  return Status::InvalidArgument("line " + std::to_string(line) + ": the frame at " +
                                 Number(frames.back().seconds()) + " s ends at robot " +
                                 std::to_string(frames.back().robots_size()) + ", the first frame has " +
                                 std::to_string(frames.front().robots_size()) + " robots");
}

}  // namespace

void AddUploadOptions(CLI::App* command, UploadOptions& options) {
  command->add_option("csv", options.csv_path, std::string("Trajectory CSV (") + kTrajectoryCsvHeader + ")")
      ->required()
      ->check(CLI::ExistingFile);
  command->add_option("--platform", options.platform, "The platform that produced the recording")->required();
  command->add_option("--gateway-id", options.gateway_id,
                      "Names the sender; with the sequence numbers it makes the upload idempotent")
      ->required();
  AddConfigurationFlags(command, options.configuration);
  command->add_option("--label", options.label, "What the motion is known to be: random or collective")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, v1::Label>{{"random", v1::LABEL_RANDOM}, {"collective", v1::LABEL_COLLECTIVE}}))
      ->option_text("random|collective");
  // 4096 is the server's limit on frames per window.
  command->add_option("--window-frames", options.window_frames, "Frames (control ticks) per telemetry window")
      ->capture_default_str()
      ->check(CLI::Range(1, 4096));
  command->add_option("--first-sequence", options.first_sequence,
                      "Sequence number of the first window; continue another recording of the same gateway "
                      "after the last one the server holds")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
}

Result<std::vector<v1::Frame>> ParseTrajectoryCsv(std::string_view csv) {
  std::vector<v1::Frame> frames;
  size_t line_number = 0, last_row_line = 0;
  for (size_t start = 0; start < csv.size();) {
    const size_t newline = csv.find('\n', start);
    std::string_view line = csv.substr(start, newline == std::string_view::npos ? std::string_view::npos : newline - start);
    start = newline == std::string_view::npos ? csv.size() : newline + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line_number == 1) {
      COMOT_RETURN_IF_ERROR(CheckHeader(line));
      continue;
    }
    if (line.empty()) continue;
    const std::vector<std::string_view> fields = SplitFields(line);
    if (fields.size() != kColumns) {
      return Status::InvalidArgument("line " + std::to_string(line_number) + ": expected " +
                                     std::to_string(kColumns) + " columns (" + kTrajectoryCsvHeader + "), found " +
                                     std::to_string(fields.size()));
    }
    double values[kColumns] = {};
    int robot = 0;
    for (int c = 0; c < kColumns; ++c) {
      if (c == 1) {
        Result<int> number = ParseRobot(fields[c], line_number);
        if (!number.ok()) return number.status();
        robot = *number;
        continue;
      }
      Result<double> value = ParseNumber(fields[c], line_number, c);
      if (!value.ok()) return value.status();
      values[c] = *value;
    }

    if (frames.empty() || values[0] != frames.back().seconds()) {
      if (!frames.empty() && values[0] < frames.back().seconds()) {
        return Status::InvalidArgument(Where(line_number, 0) + ": time " + std::string(fields[0]) +
                                       " s is before the previous frame's " +
                                       Number(frames.back().seconds()) + " s (rows must be in time order)");
      }
      COMOT_RETURN_IF_ERROR(CheckComplete(frames, last_row_line));
      frames.emplace_back().set_seconds(values[0]);
    }
    v1::Frame& frame = frames.back();
    const int expected = frame.robots_size() + 1;
    if (frames.size() > 1 && expected > frames.front().robots_size()) {
      return Status::InvalidArgument(Where(line_number, 1) + ": the frame at " + std::string(fields[0]) +
                                     " s has more robots than the first frame (" +
                                     std::to_string(frames.front().robots_size()) + ")");
    }
    if (robot != expected) {
      return Status::InvalidArgument(Where(line_number, 1) + ": robot " + std::to_string(robot) + " where robot " +
                                     std::to_string(expected) + " was expected (each frame lists robots 1, 2, ... in order)");
    }
    v1::RobotState& state = *frame.add_robots();
    state.set_x(values[2]);
    state.set_y(values[3]);
    state.set_vx(values[4]);
    state.set_vy(values[5]);
    state.set_heading(values[6]);
    last_row_line = line_number;
  }
  if (line_number == 0) return Status::InvalidArgument("line 1: empty file (expected the header " + std::string(kTrajectoryCsvHeader) + ")");
  if (frames.empty()) return Status::InvalidArgument("no data rows after the header");
  COMOT_RETURN_IF_ERROR(CheckComplete(frames, last_row_line));
  return frames;
}

std::vector<v1::TelemetryWindow> SplitIntoWindows(const v1::TelemetryWindow& header,
                                                  const std::vector<v1::Frame>& frames, int window_frames,
                                                  uint64_t first_sequence) {
  std::vector<v1::TelemetryWindow> windows;
  const size_t size = static_cast<size_t>(window_frames);
  for (size_t begin = 0; begin < frames.size(); begin += size) {
    v1::TelemetryWindow& window = windows.emplace_back(header);
    window.set_sequence(first_sequence + windows.size() - 1);
    const size_t end = std::min(frames.size(), begin + size);
    for (size_t f = begin; f < end; ++f) *window.add_frames() = frames[f];
  }
  return windows;
}

}  // namespace comot::cli
