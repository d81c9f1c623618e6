// A program under test as a child process: started with its flags, stdout and stderr in files, its
// output awaited by pattern, signalled, and reaped with its exit status. For the tests that run
// comotd and comot-gateway as a user does — and kill -9 them.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace comot::testing {

inline std::string ReadWholeFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

class ChildProcess {
 public:
  // Output goes to <dir>/<label>.stdout.N and .stderr.N, N counting the starts of this test binary.
  ChildProcess(const std::string& binary, const std::filesystem::path& dir, const std::string& label,
               std::vector<std::string> args)
      : out_(dir / (label + ".stdout." + std::to_string(++starts_))),
        err_(dir / (label + ".stderr." + std::to_string(starts_))) {
    args.insert(args.begin(), binary);
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(::open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600), STDOUT_FILENO);
      ::dup2(::open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600), STDERR_FILENO);
      std::vector<char*> argv;
      for (std::string& arg : args) argv.push_back(arg.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      ::_exit(127);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  ~ChildProcess() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }

  // The first match of `pattern` in stdout + stderr within `timeout`: its groups, [0] the whole
  // match. None when the process ended first or nothing matched in time.
  std::optional<std::vector<std::string>> WaitForOutput(const std::regex& pattern, std::chrono::milliseconds timeout) {
    for (auto deadline = std::chrono::steady_clock::now() + timeout;;) {
      const bool ended = HasExited(std::chrono::milliseconds(0));
      const std::string text = out() + err();
      std::smatch match;
      if (std::regex_search(text, match, pattern)) return std::vector<std::string>(match.begin(), match.end());
      if (ended || std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  void Signal(int signal_number) const { ::kill(pid_, signal_number); }

  // Whether it exited within `timeout`; its exit status in exit_code() (128 + signal when killed).
  bool HasExited(std::chrono::milliseconds timeout) {
    for (auto deadline = std::chrono::steady_clock::now() + timeout;;) {
      int status = 0;
      if (!exited_ && ::waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      if (exited_ || std::chrono::steady_clock::now() >= deadline) return exited_;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  int exit_code() const { return exit_code_; }
  std::string out() const { return ReadWholeFile(out_); }
  std::string err() const { return ReadWholeFile(err_); }

 private:
  static inline int starts_ = 0;
  std::filesystem::path out_, err_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int exit_code_ = -1;
};

}  // namespace comot::testing
