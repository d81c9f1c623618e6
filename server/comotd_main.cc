// comotd: the comot tuning server. Parses its flags, starts the server (comotd.h), prints where it
// listens, and serves until SIGTERM or SIGINT, then drains and exits 0. Exit 2 for bad flags, 1 when
// the server cannot start (the message says why: the database, an artefact, an address in use).
#include <chrono>
#include <iostream>

#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "server/comotd.h"
#include "server/server_options.h"
#include "server/signals.h"

namespace {

// How long calls still in flight at SIGTERM (uploads, live tuning) may take to finish.
constexpr std::chrono::seconds kDrainGrace(10);

}  // namespace

int main(int argc, char** argv) {
  // Before any thread exists, so every thread inherits the blocked signals.
  const comot::server::TerminationSignals signals;

  CLI::App app{"comotd: the comot swarm-tuning server (gRPC and HTTP/JSON)"};
  comot::server::ServerOptions options;
  comot::server::AddServerOptions(&app, &options);
  CLI11_PARSE(app, argc, argv);
  if (comot::Status valid = comot::server::ValidateServerOptions(options); !valid.ok()) {
    std::cerr << "comotd: " << valid.message() << "\n";
    return 2;
  }

  // Logs go to stderr; stdout carries only the addresses, for scripts that start comotd.
  spdlog::set_default_logger(spdlog::stderr_color_mt("comotd"));
  spdlog::set_level(spdlog::level::from_str(options.log_level));

  comot::Result<std::unique_ptr<comot::server::Comotd>> server = comot::server::Comotd::Start(options);
  if (!server.ok()) {
    spdlog::critical("cannot start: {}", server.status().message());
    return 1;
  }
  std::cout << "comotd " << COMOT_VERSION << " serving\n"
            << "  gRPC " << (*server)->grpc_address() << (options.tls() ? " (TLS)" : "") << "\n"
            << "  HTTP " << (*server)->http_address() << std::endl;

  const int signal_number = signals.Wait();
  spdlog::info("signal {}: draining", signal_number);
  (*server)->Shutdown(kDrainGrace);
  server->reset();
  spdlog::info("stopped; database closed");
  return 0;
}
