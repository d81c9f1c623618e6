// Shared plumbing of comotctl's commands: errors, files, progress, tables, and the bundled defaults.
#pragma once

#include <chrono>
#include <functional>
#include <ostream>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/common/status.h"
#include "engine/platform/presets.h"
#include "engine/recognition/knowledge_base.h"
#include "engine/transfer/source_statistics.h"
#include "engine/tuning/comot_policy.h"

namespace comot::cli {

// Thrown by commands; main prints "comotctl: <message>" and exits with `exit_code`.
class CommandError : public std::runtime_error {
 public:
  explicit CommandError(const std::string& message, int exit_code = 1)
      : std::runtime_error(message), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

// Unwraps a Result or throws its message with `context` in front.
template <typename T>
T Require(Result<T> result, const std::string& context) {
  if (!result.ok()) throw CommandError(context + ": " + result.status().message());
  return std::move(result).value();
}
void Require(const Status& status, const std::string& context);

std::string ReadFile(const std::string& path);
void WriteFile(const std::string& path, const std::string& contents);
// Streams into `path` through `write` (for files too large to hold as one string); like WriteFile,
// the target only appears once everything was written.
void WriteFileWith(const std::string& path, const std::function<void(std::ostream&)>& write);

// The knowledge base at `path`, or the bundled one when `path` is empty.
KnowledgeBase LoadKnowledgeBase(const std::string& path);
const std::vector<Preset>& BundledPresets();
// The policy at `path`, or the bundled one when `path` is empty; checked against `kb`.
ComotPolicy LoadPolicy(const std::string& path, const KnowledgeBase& kb);

// The boid source statistics at `path`, or the bundled ones when `path` is empty.
SourceStatistics LoadSourceStatistics(const std::string& path);

// Configuration from a preset name and/or "Name=value,..." assignments (applied over the preset).
SwarmParams ResolveParams(const std::string& platform, const std::string& preset,
                          const std::string& assignments);

// A one-line progress bar with rate and ETA on stderr; redraws in place on a terminal, otherwise
// prints a line every 10 %.
class ProgressBar {
 public:
  ProgressBar(std::string label, std::string unit);
  void Update(int64_t done, int64_t total, const std::string& extra = "");
  void Finish();

 private:
  std::string label_;
  std::string unit_;
  std::chrono::steady_clock::time_point start_;
  bool interactive_;
  int last_decile_ = -1;
  bool drawn_ = false;
};

// Left-aligned text table with a header row.
class Table {
 public:
  explicit Table(std::vector<std::string> header) : rows_{std::move(header)} {}
  void Add(std::vector<std::string> row) { rows_.push_back(std::move(row)); }
  std::string Render() const;

 private:
  std::vector<std::vector<std::string>> rows_;
};

// Runs task 0 … n−1 on `threads` workers; the first failure stops the rest and is rethrown.
void RunParallel(size_t tasks, int threads, const std::function<void(size_t)>& run);

std::string Fixed(double value, int decimals);
std::string FormatSeconds(double seconds);
nlohmann::json ParamsToJson(const SwarmParams& params);

}  // namespace comot::cli
