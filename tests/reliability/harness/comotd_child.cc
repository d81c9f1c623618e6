#include "tests/reliability/harness/comotd_child.h"

#include <csignal>
#include <regex>

#include "tests/reliability/harness/process_status.h"

namespace comot::reliability {
namespace {

using namespace std::chrono_literals;

std::vector<std::string> Flags(const ComotdLaunch& launch) {
  std::vector<std::string> flags{"--grpc-listen", launch.grpc_listen, "--http-listen", "127.0.0.1:0",
                                 "--db",          launch.db.string(), "--token-file",  launch.token_file.string()};
  flags.insert(flags.end(), launch.extra_flags.begin(), launch.extra_flags.end());
  return flags;
}

}  // namespace

ComotdChild::ComotdChild(const ComotdLaunch& launch)
    : process_(launch.binary, launch.output_dir, "comotd", Flags(launch)) {}

Result<std::unique_ptr<ComotdChild>> ComotdChild::Start(const ComotdLaunch& launch) {
  std::unique_ptr<ComotdChild> child(new ComotdChild(launch));
  const std::optional<std::vector<std::string>> addresses =
      child->process_.WaitForOutput(std::regex(R"(gRPC (\S+)[\s\S]*HTTP http://127\.0\.0\.1:(\d+))"), 10s);
  if (!addresses) return Status::Internal("comotd did not start serving: " + child->log());
  child->grpc_address_ = (*addresses)[1];
  child->http_port_ = std::stoi((*addresses)[2]);
  const std::optional<pid_t> pid = FindChild("comotd");
  if (!pid) return Status::Internal("comotd serves but is not among this process's children in /proc");
  child->pid_ = *pid;
  return child;
}

void ComotdChild::Kill() {
  process_.Signal(SIGKILL);
  process_.HasExited(10s);
}

std::optional<int> ComotdChild::Stop(std::chrono::milliseconds timeout) {
  process_.Signal(SIGTERM);
  if (!process_.HasExited(timeout)) return std::nullopt;
  return process_.exit_code();
}

}  // namespace comot::reliability
