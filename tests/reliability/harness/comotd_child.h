// comotd as a lab runs it — its own process, its flags, a real SQLite file — started through
// comot::testing::ChildProcess (server/child_process.h) for the tests and the load bench that kill
// it, starve it or flood it: the addresses it prints, its pid for /proc, SIGKILL and SIGTERM.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/common/status.h"
#include "server/child_process.h"

namespace comot::reliability {

struct ComotdLaunch {
  std::string binary;
  std::filesystem::path output_dir;  // the process's stdout and stderr files
  std::filesystem::path db;
  std::filesystem::path token_file;
  // Port 0 picks a free one; a test that restarts comotd under a gateway that keeps reconnecting
  // names a fixed one.
  std::string grpc_listen = "127.0.0.1:0";
  std::vector<std::string> extra_flags = {};
};

class ComotdChild {
 public:
  // Started and serving: it printed both addresses within 10 s. Otherwise the error quotes its log.
  static Result<std::unique_ptr<ComotdChild>> Start(const ComotdLaunch& launch);

  const std::string& grpc_address() const { return grpc_address_; }
  int http_port() const { return http_port_; }
  pid_t pid() const { return pid_; }

  // SIGKILL, and reaped.
  void Kill();
  // SIGTERM (it drains its streams first): its exit code, or none if it did not end within `timeout`.
  std::optional<int> Stop(std::chrono::milliseconds timeout);
  std::string log() const { return process_.err(); }

 private:
  explicit ComotdChild(const ComotdLaunch& launch);

  testing::ChildProcess process_;
  std::string grpc_address_;
  int http_port_ = 0;
  pid_t pid_ = 0;
};

}  // namespace comot::reliability
