// Waiting for SIGTERM or SIGINT so that main can shut down in order (stop taking requests, drain
// streams, finish transactions) instead of being killed mid-write.
//
// The signals are blocked and then collected synchronously with sigwait(2): no handler runs at an
// arbitrary point, and the thread that waits may do anything once it returns. The block must be in
// place before any other thread starts (threads inherit it), so construct TerminationSignals first
// thing in main.
#pragma once

#include <signal.h>

#include <chrono>
#include <optional>

namespace comot::server {

class TerminationSignals {
 public:
  // Blocks SIGTERM and SIGINT in the calling thread (and so in every thread it starts afterwards),
  // and ignores SIGPIPE, which a client closing its socket early would otherwise use to end the
  // process.
  TerminationSignals();

  // Blocks until SIGTERM or SIGINT arrives; returns which.
  int Wait() const;

  // As Wait, but gives up after `timeout`.
  std::optional<int> WaitFor(std::chrono::milliseconds timeout) const;

 private:
  sigset_t set_;
};

}  // namespace comot::server
