// PrivateBus: a throw-away D-Bus daemon for tests, so the BlueZ transport and the fake BlueZ meet on a
// bus of their own and never on the machine's system bus (where the real org.bluez lives, and which
// CI machines may not have at all). The daemon runs as a child process with a generated configuration
// in a fresh temporary directory: anyone may own any name and send anything, clients authenticate
// with EXTERNAL, and it listens on a socket inside that directory.
//
// Guarantees: Start() returns once the daemon has printed its address (or fails within
// `startup_timeout`); the destructor terminates and reaps the daemon and removes the directory. Not
// thread-safe; one owner, typically a test fixture.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "engine/common/status.h"

extern char** environ;

namespace comot::sphero::testing {

class PrivateBus {
 public:
  static Result<std::unique_ptr<PrivateBus>> Start(
      std::chrono::milliseconds startup_timeout = std::chrono::milliseconds(5000)) {
    std::unique_ptr<PrivateBus> bus(new PrivateBus());
    Status started = bus->Launch(startup_timeout);
    if (!started.ok()) return started;
    return bus;
  }

  PrivateBus(const PrivateBus&) = delete;
  PrivateBus& operator=(const PrivateBus&) = delete;

  ~PrivateBus() {
    if (pid_ > 0) {
      ::kill(pid_, SIGTERM);
      int status = 0;
      while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
      }
    }
    if (!directory_.empty()) {
      std::error_code ignored;
      std::filesystem::remove_all(directory_, ignored);
    }
  }

  // "unix:path=/tmp/comot-bus-XXXXXX/dbus-…,guid=…", for createSessionBusConnectionWithAddress or
  // DBUS_SYSTEM_BUS_ADDRESS.
  const std::string& address() const { return address_; }
  pid_t pid() const { return pid_; }

 private:
  PrivateBus() = default;

  Status Launch(std::chrono::milliseconds startup_timeout) {
    std::string pattern = (std::filesystem::temp_directory_path() / "comot-bus-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) {
      return Status::Internal("private bus: cannot create a temporary directory: " + std::string(std::strerror(errno)));
    }
    directory_ = pattern;
    const std::string config_path = directory_ + "/bus.conf";
    {
      std::ofstream config(config_path);
      config << "<!DOCTYPE busconfig PUBLIC \"-//freedesktop//DTD D-BUS Bus Configuration 1.0//EN\"\n"
                " \"http://www.freedesktop.org/standards/dbus/1.0/busconfig.dtd\">\n"
                "<busconfig>\n"
                "  <type>session</type>\n"
                "  <listen>unix:dir=" << directory_ << "</listen>\n"
                "  <auth>EXTERNAL</auth>\n"
                "  <policy context=\"default\">\n"
                "    <allow user=\"*\"/>\n"
                "    <allow own=\"*\"/>\n"
                "    <allow send_destination=\"*\" eavesdrop=\"true\"/>\n"
                "    <allow receive_sender=\"*\"/>\n"
                "    <allow eavesdrop=\"true\"/>\n"
                "  </policy>\n"
                "</busconfig>\n";
      if (!config) return Status::Internal("private bus: cannot write " + config_path);
    }

    int pipe_fds[2];
    // The read end must not leak into the daemon (it would never see EOF otherwise); the write end
    // must, since the daemon prints its address there.
    if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
      return Status::Internal("private bus: pipe: " + std::string(std::strerror(errno)));
    }
    const int read_fd = pipe_fds[0];
    const int write_fd = pipe_fds[1];
    // dup2 onto itself does not clear FD_CLOEXEC, so the child gets a copy at a fixed number instead.
    constexpr int kChildAddressFd = 3;
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, write_fd, kChildAddressFd);
    // The daemon's complaints (e.g. that it may not raise its fd limit) would clutter test output;
    // they are kept for the error message when it fails to start.
    log_path_ = directory_ + "/dbus-daemon.log";
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);

    std::vector<std::string> arguments = {"dbus-daemon", "--nofork",
                                          "--print-address=" + std::to_string(kChildAddressFd),
                                          "--config-file=" + config_path};
    std::vector<char*> argv;
    for (auto& argument : arguments) argv.push_back(argument.data());
    argv.push_back(nullptr);
    const int spawn_error = ::posix_spawnp(&pid_, "dbus-daemon", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(write_fd);
    if (spawn_error != 0) {
      pid_ = -1;
      ::close(read_fd);
      return Status::FailedPrecondition("private bus: cannot start dbus-daemon: " +
                                        std::string(std::strerror(spawn_error)));
    }

    Status read = ReadAddress(read_fd, startup_timeout);
    ::close(read_fd);
    if (read.ok()) return read;
    std::ifstream log(log_path_);
    const std::string complaints((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
    return Status::Internal(read.message() + (complaints.empty() ? "" : ": " + complaints));
  }

  Status ReadAddress(int read_fd, std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    std::string text;
    while (text.find('\n') == std::string::npos) {
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return Status::Internal("private bus: dbus-daemon printed no address in time");
      pollfd poll_fd{read_fd, POLLIN, 0};
      const int ready = ::poll(&poll_fd, 1, static_cast<int>(left.count()));
      if (ready < 0 && errno == EINTR) continue;
      if (ready <= 0) continue;
      char buffer[256];
      const ssize_t got = ::read(read_fd, buffer, sizeof buffer);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) return Status::Internal("private bus: dbus-daemon exited before printing its address");
      text.append(buffer, static_cast<size_t>(got));
    }
    address_ = text.substr(0, text.find('\n'));
    return Status::Ok();
  }

  pid_t pid_ = -1;
  std::string directory_;
  std::string log_path_;
  std::string address_;
};

}  // namespace comot::sphero::testing
