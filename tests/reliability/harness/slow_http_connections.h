// TCP connections to comotd's HTTP port held open as a slow-loris attacker holds them: each sends a
// kind's prefix at once, then the kind's trickle one byte per period, never completing its request
// unless the kind says so. One thread serves them all with poll(), so a thousand cost the client a
// thread; it notes when the server closed each (its request timeout, or an early refusal) and the
// status line of whatever the server answered.
#pragma once

#include <atomic>
#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

namespace comot::reliability {

struct SlowConnectionKind {
  std::string name;
  std::string prefix;   // sent as soon as the connection is up
  std::string trickle;  // then one byte per period
};

// An idle connection; one that sends a request head that never ends, a byte at a time.
SlowConnectionKind IdleConnection();
SlowConnectionKind TricklingHead();

struct SlowConnectionResult {
  size_t kind = 0;
  bool connected = false;
  // Seconds from the connection's opening to the server's close; none while it stayed open.
  std::optional<double> closed_after;
  // The first line the server sent, e.g. "HTTP/1.1 408 Request Timeout"; empty when it sent nothing.
  std::string status_line;
};

class SlowHttpConnections {
 public:
  // Opens `count` connections to 127.0.0.1:`port`, connection i of kind i modulo their number.
  SlowHttpConnections(int port, int count, std::vector<SlowConnectionKind> kinds,
                      std::chrono::milliseconds trickle_period);
  SlowHttpConnections(const SlowHttpConnections&) = delete;
  SlowHttpConnections& operator=(const SlowHttpConnections&) = delete;
  ~SlowHttpConnections();

  // Connections the server has not closed yet.
  int open() const { return open_; }
  // Stops trickling, closes what is still open and says what happened to each.
  std::vector<SlowConnectionResult> Stop();

 private:
  struct Connection;
  void Serve();

  const std::vector<SlowConnectionKind> kinds_;
  const std::chrono::milliseconds trickle_period_;
  std::vector<Connection> connections_;
  std::atomic<int> open_{0};
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace comot::reliability
