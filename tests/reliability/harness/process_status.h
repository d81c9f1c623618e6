// What a process costs the machine, from /proc/PID/status: resident memory now and at its peak, and
// its threads — the figures "server RSS bounded and stated" is read from — and a sampler that keeps
// their highs over a phase of a run.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <string_view>
#include <thread>

namespace comot::reliability {

struct ProcessStatus {
  double rss_mib = 0;  // VmRSS
  double hwm_mib = 0;  // VmHWM: the highest VmRSS since the process started
  int threads = 0;
};

// None once the process is gone.
std::optional<ProcessStatus> ReadProcessStatus(pid_t pid);

// The newest child of this process whose command name (/proc/PID/comm) is `command`: how a program
// started through comot::testing::ChildProcess, which keeps its pid to itself, is found.
std::optional<pid_t> FindChild(std::string_view command);

// Reads a process's status every `period` on a thread of its own.
class ProcessSampler {
 public:
  ProcessSampler(pid_t pid, std::chrono::milliseconds period);
  ProcessSampler(const ProcessSampler&) = delete;
  ProcessSampler& operator=(const ProcessSampler&) = delete;
  ~ProcessSampler();

  // The highest VmRSS and thread count seen since the previous call (or the start), and the
  // latest VmHWM; it starts the next phase.
  ProcessStatus TakePeaks();

 private:
  void Sample();

  const pid_t pid_;
  std::mutex mutex_;
  ProcessStatus peaks_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace comot::reliability
