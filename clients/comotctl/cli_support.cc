#include "clients/comotctl/cli_support.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <cmath>
#include <cstdio>
#include <limits>
#include <fstream>
#include <iostream>
#include <sstream>

#include "data/bundled_data.h"

namespace comot::cli {

void Require(const Status& status, const std::string& context) {
  if (!status.ok()) throw CommandError(context + ": " + status.message());
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CommandError("cannot open '" + path + "' for reading");
  std::ostringstream contents;
  contents << in.rdbuf();
  return contents.str();
}

void WriteFileWith(const std::string& path, const std::function<void(std::ostream&)>& write) {
  // Write beside the target and rename, so a failed write never leaves a truncated artefact.
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw CommandError("cannot open '" + temporary + "' for writing");
    write(out);
    out.flush();
    if (!out) throw CommandError("writing '" + temporary + "' failed");
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    throw CommandError("cannot move '" + temporary + "' to '" + path + "'");
  }
}

void WriteFile(const std::string& path, const std::string& contents) {
  WriteFileWith(path, [&contents](std::ostream& out) { out << contents; });
}

KnowledgeBase LoadKnowledgeBase(const std::string& path) {
  if (!path.empty()) return Require(KnowledgeBase::FromJson(ReadFile(path)), path);
  const std::string_view bundled = embedded::KnowledgeBaseJson();
  if (bundled.empty()) {
    throw CommandError("this build has no bundled knowledge base: run `make knowledge-base` and rebuild, "
                       "or pass --kb FILE");
  }
  return Require(KnowledgeBase::FromJson(bundled), "bundled knowledge base");
}

ComotPolicy LoadPolicy(const std::string& path, const KnowledgeBase& kb) {
  if (!path.empty()) return Require(ComotPolicy::FromJson(ReadFile(path), kb, BoidPlatform()), path);
  const std::string_view bundled = embedded::PolicyJson();
  if (bundled.empty()) {
    throw CommandError("this build has no bundled policy: run `make policy` and rebuild, or pass --policy FILE");
  }
  return Require(ComotPolicy::FromJson(bundled, kb, BoidPlatform()), "bundled policy");
}

SourceStatistics LoadSourceStatistics(const std::string& path) {
  if (!path.empty()) return Require(SourceStatistics::FromJson(ReadFile(path)), path);
  const std::string_view bundled = embedded::SourceStatisticsJson();
  if (bundled.empty()) {
    throw CommandError("this build has no bundled source statistics: run `make source-statistics` and rebuild, "
                       "or pass --source FILE");
  }
  return Require(SourceStatistics::FromJson(bundled), "bundled source statistics");
}

const std::vector<Preset>& BundledPresets() {
  static const std::vector<Preset> presets =
      Require(ParsePresets(embedded::PresetsJson()), "bundled presets");
  return presets;
}

SwarmParams ResolveParams(const std::string& platform, const std::string& preset,
                          const std::string& assignments) {
  SwarmParams base;
  if (!preset.empty()) {
    const Preset* found = FindPreset(BundledPresets(), platform, preset);
    if (!found) {
      std::string names;
      for (const Preset& p : PresetsOf(BundledPresets(), platform)) {
        names += (names.empty() ? "" : ", ") + p.name;
      }
      throw CommandError("unknown " + platform + " preset '" + preset + "' (known: " + names + ")", 2);
    }
    base = found->params;
  } else if (assignments.empty()) {
    throw CommandError("give a configuration: --preset NAME and/or --params Ws=...,Wa=...", 2);
  }
  if (assignments.empty()) return base;
  SwarmParams all_named;
  if (preset.empty()) {
    // Without a preset every parameter must be named, so nothing is silently zero.
    const SwarmParams sentinel = [] {
      SwarmParams s;
      s.values.fill(std::numeric_limits<double>::quiet_NaN());
      return s;
    }();
    all_named = Require(ParseParamAssignments(assignments, sentinel), "--params");
    for (int i = 0; i < kParamCount; ++i) {
      if (std::isnan(all_named.values[i])) {
        throw CommandError("--params: " + std::string(kParamNames[i]) +
                               " is missing (name all 11 parameters or start from --preset)",
                           2);
      }
    }
    return all_named;
  }
  return Require(ParseParamAssignments(assignments, base), "--params");
}

ProgressBar::ProgressBar(std::string label, std::string unit)
    : label_(std::move(label)), unit_(std::move(unit)), start_(std::chrono::steady_clock::now()),
      interactive_(isatty(STDERR_FILENO) != 0) {}

void ProgressBar::Update(int64_t done, int64_t total, const std::string& extra) {
  const double fraction = total > 0 ? std::min(1.0, static_cast<double>(done) / static_cast<double>(total)) : 1.0;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : 0.0;
  const int decile = static_cast<int>(fraction * 10);
  if (!interactive_ && decile == last_decile_) return;
  last_decile_ = decile;
  constexpr int kWidth = 30;
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(kWidth + 2, ' ');  // built in place: GCC 12 misreports "[" + std::string(...)
  bar.front() = '[';
  bar.back() = ']';
  std::fill_n(bar.begin() + 1, filled, '#');
  char line[256];
  std::snprintf(line, sizeof line, "%s %s %3.0f%% %lld/%lld %s  %.0f %s/s  ETA %s %s", label_.c_str(),
                bar.c_str(), fraction * 100.0, static_cast<long long>(done), static_cast<long long>(total),
                unit_.c_str(), elapsed > 0 ? static_cast<double>(done) / elapsed : 0.0, unit_.c_str(),
                FormatSeconds(eta).c_str(), extra.c_str());
  std::cerr << (interactive_ ? "\r" : "") << line << (interactive_ ? "\033[K" : "\n") << std::flush;
  drawn_ = true;
}

void ProgressBar::Finish() {
  if (drawn_ && interactive_) std::cerr << "\n";
  drawn_ = false;
}

std::string Table::Render() const {
  std::vector<size_t> width;
  for (const auto& row : rows_) {
    if (width.size() < row.size()) width.resize(row.size(), 0);
    for (size_t c = 0; c < row.size(); ++c) width[c] = std::max(width[c], row[c].size());
  }
  std::string out;
  for (size_t r = 0; r < rows_.size(); ++r) {
    for (size_t c = 0; c < rows_[r].size(); ++c) {
      out += rows_[r][c];
      if (c + 1 < rows_[r].size()) out += std::string(width[c] - rows_[r][c].size() + 2, ' ');
    }
    out += "\n";
    if (r == 0) {
      for (size_t c = 0; c < width.size(); ++c) out += std::string(width[c], '-') + (c + 1 < width.size() ? "  " : "");
      out += "\n";
    }
  }
  return out;
}

void RunParallel(size_t tasks, int threads, const std::function<void(size_t)>& run) {
  std::atomic<size_t> next{0};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  const auto work = [&] {
    for (size_t i = next++; i < tasks; i = next++) {
      try {
        run(i);
      } catch (...) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = tasks;
      }
    }
  };
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t) workers.emplace_back(work);
  for (std::thread& w : workers) w.join();
  if (failure) std::rethrow_exception(failure);
}

std::string Fixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  return buffer;
}

std::string FormatSeconds(double seconds) {
  const auto s = static_cast<long long>(seconds + 0.5);
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%02lld:%02lld", s / 60, s % 60);
  return buffer;
}

nlohmann::json ParamsToJson(const SwarmParams& params) {
  nlohmann::json json = nlohmann::json::object();
  for (int i = 0; i < kParamCount; ++i) json[std::string(kParamNames[i])] = params.values[i];
  return json;
}

}  // namespace comot::cli
