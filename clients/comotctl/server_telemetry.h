// `comotctl server telemetry upload`: its options, and the recording it uploads — the trajectory
// CSV that `comotctl platform run` writes (header seconds,robot,x,y,vx,vy,heading; one row per
// robot and control tick) grouped into frames by time and cut into TelemetryWindows.
//
// Sequence numbers are the window's place in the recording (first_sequence, first_sequence + 1,
// ...), not "after whatever the server holds": the server is idempotent on (gateway id, sequence),
// so uploading the same recording again is acknowledged as duplicates instead of stored twice.
// Another recording under the same gateway id continues with --first-sequence.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "clients/comotctl/server_configuration.h"
#include "comot/v1/types.pb.h"
#include "engine/common/status.h"

namespace comot::cli {

inline constexpr const char* kTrajectoryCsvHeader = "seconds,robot,x,y,vx,vy,heading";

struct UploadOptions {
  std::string csv_path;
  std::string platform;
  std::string gateway_id;
  ConfigurationFlags configuration;
  v1::Label label = v1::LABEL_UNLABELLED;  // unlabelled: the window carries no label
  int window_frames = 10;  // ten control ticks, comot's window everywhere
  uint64_t first_sequence = 1;
};

// Declares the upload's arguments on `command`, checked as far as they can be without the server.
void AddUploadOptions(CLI::App* command, UploadOptions& options);

// Frames in time order; rows with the same `seconds` are one frame, and every frame lists the same
// robots 1, 2, ... in order (the order identifies robots within a window). INVALID_ARGUMENT names
// the line and column of the first problem, e.g. "line 7, column 4 (y): 'abc' is not a finite number".
Result<std::vector<v1::Frame>> ParseTrajectoryCsv(std::string_view csv);

// Consecutive runs of `window_frames` frames (the last may be shorter), each a copy of `header`
// (gateway, platform, behaviour, label) with its frames and sequence first_sequence + index.
std::vector<v1::TelemetryWindow> SplitIntoWindows(const v1::TelemetryWindow& header,
                                                  const std::vector<v1::Frame>& frames, int window_frames,
                                                  uint64_t first_sequence);

}  // namespace comot::cli
