#include "tests/reliability/harness/process_status.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace comot::reliability {
namespace {

// Fields 4 (ppid) and 22 (starttime) of /proc/PID/stat, counted after the parenthesised command name,
// which may hold spaces.
std::optional<std::pair<pid_t, unsigned long long>> ParentAndStart(const std::filesystem::path& proc) {
  std::ifstream file(proc / "stat");
  std::string line;
  if (!std::getline(file, line)) return std::nullopt;
  const size_t after_name = line.rfind(')');
  if (after_name == std::string::npos) return std::nullopt;
  std::istringstream fields(line.substr(after_name + 2));
  std::string state;
  pid_t parent = 0;
  fields >> state >> parent;
  std::string skipped;
  for (int field = 5; field < 22; ++field) fields >> skipped;
  unsigned long long start = 0;
  fields >> start;
  if (!fields) return std::nullopt;
  return std::pair{parent, start};
}

}  // namespace

std::optional<ProcessStatus> ReadProcessStatus(pid_t pid) {
  std::ifstream file("/proc/" + std::to_string(pid) + "/status");
  ProcessStatus status;
  bool found = false;
  for (std::string line; std::getline(file, line);) {
    std::istringstream value(line.substr(line.find(':') + 1));
    if (line.starts_with("VmRSS:")) {
      value >> status.rss_mib;
      status.rss_mib /= 1024.0;
      found = true;
    } else if (line.starts_with("VmHWM:")) {
      value >> status.hwm_mib;
      status.hwm_mib /= 1024.0;
    } else if (line.starts_with("Threads:")) {
      value >> status.threads;
    }
  }
  return found ? std::optional(status) : std::nullopt;
}

std::optional<pid_t> FindChild(std::string_view command) {
  std::optional<pid_t> newest;
  unsigned long long newest_start = 0;
  std::error_code error;
  for (auto it = std::filesystem::directory_iterator("/proc", error);
       !error && it != std::filesystem::directory_iterator(); it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream comm(it->path() / "comm");
    std::string comm_name;
    if (!std::getline(comm, comm_name) || comm_name != command) continue;
    const auto parent_and_start = ParentAndStart(it->path());
    if (!parent_and_start || parent_and_start->first != ::getpid()) continue;
    if (!newest || parent_and_start->second >= newest_start) {
      newest = static_cast<pid_t>(std::stol(name));
      newest_start = parent_and_start->second;
    }
  }
  return newest;
}

ProcessSampler::ProcessSampler(pid_t pid, std::chrono::milliseconds period)
    : pid_(pid), thread_([this, period] {
        while (!stop_) {
          Sample();
          std::this_thread::sleep_for(period);
        }
      }) {}

ProcessSampler::~ProcessSampler() {
  stop_ = true;
  thread_.join();
}

void ProcessSampler::Sample() {
  const std::optional<ProcessStatus> now = ReadProcessStatus(pid_);
  if (!now) return;
  std::lock_guard lock(mutex_);
  peaks_.rss_mib = std::max(peaks_.rss_mib, now->rss_mib);
  peaks_.hwm_mib = now->hwm_mib;
  peaks_.threads = std::max(peaks_.threads, now->threads);
}

ProcessStatus ProcessSampler::TakePeaks() {
  Sample();
  std::lock_guard lock(mutex_);
  const ProcessStatus peaks = peaks_;
  peaks_ = {};
  return peaks;
}

}  // namespace comot::reliability
