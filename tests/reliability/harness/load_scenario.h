// The load of issue 16 against a real comotd process on loopback, server and clients sharing the
// machine's cores:
//   1. streams: `streams` concurrent long-lived calls, half GatewayService.Connect (each its own
//      gateway of the Sphero platform) and half TelemetryService.Upload (each its own sender), every
//      one pacing Sphero windows for `stream_seconds`; meanwhile another client calls Tune back to back
//      (on a library built from the presets first) and a third polls GET /healthz; then the store is
//      held, through the API, to every acknowledged window stored exactly once;
//   2. slow HTTP: `slow_connections` held open on the HTTP port for `slow_seconds` (half idle, half
//      trickling a request head a byte a second) while /healthz is polled;
// with comotd's memory and threads (/proc) sampled throughout. bench/load_bench runs it at the
// issue's sizes; the reliability suite's load test at small ones.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "engine/common/status.h"
#include "tests/reliability/harness/latency_probe.h"
#include "tests/reliability/harness/process_status.h"
#include "tests/reliability/harness/scratch_directory.h"
#include "tests/reliability/harness/slow_http_connections.h"
#include "tests/reliability/harness/stored_once.h"
#include "tests/reliability/harness/telemetry_streams.h"

namespace comot::reliability {

struct LoadOptions {
  std::string comotd_binary;
  // comotd's flags beyond its addresses, database and token file.
  std::vector<std::string> comotd_flags;
  int streams = 200;
  std::chrono::seconds stream_seconds{60};
  double windows_per_second = 2.0;
  int slow_connections = 1000;
  std::chrono::seconds slow_seconds{20};
  std::chrono::milliseconds healthz_period{100};
  // Seeds the streams' start offsets and the Tune calls' seeds.
  std::uint64_t seed = 1;
};

struct StreamPhase {
  int connect_streams = 0;
  int upload_streams = 0;
  double seconds = 0;
  std::vector<StreamOutcome> streams;
  StoredOnce stored;
  Latencies tune;
  Latencies healthz;
  ProcessStatus server;  // peaks over the phase

  std::uint64_t refused() const;
  std::uint64_t sent() const;
  std::uint64_t acknowledged() const;
  std::uint64_t rejected() const;
  // The first refused stream's gateway and status, for the report.
  std::string first_refusal() const;
};

struct SlowPhase {
  std::vector<SlowConnectionResult> connections;
  Latencies healthz;
  ProcessStatus server;

  int connected() const;
  // Seconds after opening at which the server closed connections, ascending.
  std::vector<double> close_times() const;
};

struct LoadResults {
  int open_file_limit = 0;
  ProcessStatus server_at_start;  // serving, before any load
  StreamPhase streams;
  SlowPhase slow;
  ProcessStatus server_at_end;
  // comotd's exit code on SIGTERM at the end; -1 when it did not stop within 30 s.
  int exit_code = -1;
};

// Runs both phases on a comotd started in `dir` and stopped at the end. An error only when the run
// could not be set up (comotd did not start, the library could not be built).
Result<LoadResults> RunLoad(const LoadOptions& options, const ScratchDirectory& dir);

}  // namespace comot::reliability
