#include "tests/reliability/harness/slow_http_connections.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>

namespace comot::reliability {

using Clock = std::chrono::steady_clock;

struct SlowHttpConnections::Connection {
  int fd = -1;
  SlowConnectionResult result;
  Clock::time_point opened;
  size_t trickled = 0;
  std::string received;
};

SlowConnectionKind IdleConnection() { return {"idle", "", ""}; }

SlowConnectionKind TricklingHead() {
  // Longer than any run trickles it, and without the blank line that would end the head.
  return {"trickling head", "", "GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: " + std::string(4096, 'z')};
}

namespace {

int ConnectTo(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    ::close(fd);
    return -1;
  }
  ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
  return fd;
}

bool Send(int fd, std::string_view bytes) {
  return bytes.empty() || ::send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(bytes.size());
}

}  // namespace

SlowHttpConnections::SlowHttpConnections(int port, int count, std::vector<SlowConnectionKind> kinds,
                                         std::chrono::milliseconds trickle_period)
    : kinds_(std::move(kinds)), trickle_period_(trickle_period), connections_(static_cast<size_t>(count)) {
  for (size_t i = 0; i < connections_.size(); ++i) {
    Connection& connection = connections_[i];
    connection.result.kind = i % kinds_.size();
    connection.fd = ConnectTo(port);
    connection.opened = Clock::now();
    connection.result.connected = connection.fd >= 0 && Send(connection.fd, kinds_[connection.result.kind].prefix);
    if (connection.result.connected) ++open_;
  }
  thread_ = std::thread([this] { Serve(); });
}

SlowHttpConnections::~SlowHttpConnections() {
  if (thread_.joinable()) Stop();
}

void SlowHttpConnections::Serve() {
  const auto closed = [this](Connection& connection) {
    connection.result.closed_after = std::chrono::duration<double>(Clock::now() - connection.opened).count();
    connection.result.status_line = connection.received.substr(0, connection.received.find("\r\n"));
    ::close(connection.fd);
    connection.fd = -1;
    --open_;
  };
  std::vector<pollfd> polled;
  std::vector<Connection*> polled_connections;
  for (auto next_trickle = Clock::now() + trickle_period_; !stop_;) {
    if (Clock::now() >= next_trickle) {
      for (Connection& connection : connections_) {
        const std::string& trickle = kinds_[connection.result.kind].trickle;
        if (connection.fd < 0 || connection.trickled >= trickle.size()) continue;
        if (!Send(connection.fd, std::string_view(trickle).substr(connection.trickled++, 1))) closed(connection);
      }
      next_trickle += trickle_period_;
    }
    polled.clear();
    polled_connections.clear();
    for (Connection& connection : connections_) {
      if (connection.fd < 0) continue;
      polled.push_back({connection.fd, POLLIN | POLLRDHUP, 0});
      polled_connections.push_back(&connection);
    }
    // Short turns, so that Stop() is quick.
    const auto wait = std::min(std::chrono::duration_cast<std::chrono::milliseconds>(next_trickle - Clock::now()),
                               std::chrono::milliseconds(50));
    if (::poll(polled.data(), polled.size(), static_cast<int>(std::max<long>(wait.count(), 0))) <= 0) continue;
    for (size_t i = 0; i < polled.size(); ++i) {
      if (polled[i].revents == 0) continue;
      Connection& connection = *polled_connections[i];
      char buffer[4096];
      const ssize_t n = ::recv(connection.fd, buffer, sizeof buffer, 0);
      if (n > 0) {
        connection.received.append(buffer, static_cast<size_t>(n));
      } else if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK)) {
        closed(connection);
      }
    }
  }
}

std::vector<SlowConnectionResult> SlowHttpConnections::Stop() {
  stop_ = true;
  thread_.join();
  std::vector<SlowConnectionResult> results;
  for (Connection& connection : connections_) {
    if (connection.fd >= 0) {
      connection.result.status_line = connection.received.substr(0, connection.received.find("\r\n"));
      ::close(connection.fd);
      connection.fd = -1;
    }
    results.push_back(connection.result);
  }
  open_ = 0;
  return results;
}

}  // namespace comot::reliability
