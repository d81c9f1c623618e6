#include "server/signals.h"

#include <pthread.h>

#include <cerrno>
#include <ctime>

namespace comot::server {

TerminationSignals::TerminationSignals() {
  sigemptyset(&set_);
  sigaddset(&set_, SIGTERM);
  sigaddset(&set_, SIGINT);
  pthread_sigmask(SIG_BLOCK, &set_, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

int TerminationSignals::Wait() const {
  int signal_number = 0;
  sigwait(&set_, &signal_number);  // fails only for an invalid set
  return signal_number;
}

std::optional<int> TerminationSignals::WaitFor(std::chrono::milliseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() < 0) return std::nullopt;
    const timespec wait{static_cast<time_t>(left.count() / 1'000'000'000), static_cast<long>(left.count() % 1'000'000'000)};
    const int signal_number = sigtimedwait(&set_, nullptr, &wait);
    if (signal_number > 0) return signal_number;
    if (errno == EAGAIN) return std::nullopt;
    // EINTR: another signal interrupted the wait; wait for the rest of the time.
  }
}

}  // namespace comot::server
