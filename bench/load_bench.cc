// comotd under the load of issue 16, as a program: a real comotd process on loopback, server and
// clients sharing the machine's cores, with 200 concurrent Connect/Upload streams for 60 s while
// another client tunes and a third polls /healthz, then 1000 slow HTTP connections held open while
// /healthz is polled (tests/reliability/harness/load_scenario.h). Prints the figures beside their
// targets; exit 1 when a hard target — no refused stream, every acknowledged window stored once, a
// clean stop — fails (comotd's log and database are then kept, and their directory named).
//   load_bench [--streams 200] [--seconds 60] [--windows-per-second 2] [--slow-connections 1000]
//              [--slow-seconds 20] [--healthz-period-ms 100] [--seed 1] [--comotd PATH]
#include <CLI/CLI.hpp>
#include <cstdio>

#include "tests/reliability/harness/load_report.h"
#include "tests/reliability/harness/load_scenario.h"

int main(int argc, char** argv) {
  comot::reliability::LoadOptions options;
  options.comotd_binary = COMOTD_BINARY;
  long long stream_seconds = options.stream_seconds.count(), slow_seconds = options.slow_seconds.count();
  long long healthz_period_ms = options.healthz_period.count();
  CLI::App app{"comotd under load: many streams, Tune and /healthz beside them, slow HTTP connections"};
  app.add_option("--streams", options.streams, "concurrent streams, half Connect, half Upload")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--seconds", stream_seconds, "how long each stream streams")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--windows-per-second", options.windows_per_second, "windows each stream sends per second")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--slow-connections", options.slow_connections, "slow HTTP connections held open")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--slow-seconds", slow_seconds, "how long they are held")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--healthz-period-ms", healthz_period_ms, "time between two /healthz polls")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--seed", options.seed, "seeds the streams' start offsets and Tune's seeds")->capture_default_str();
  app.add_option("--comotd", options.comotd_binary, "the comotd binary")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  options.stream_seconds = std::chrono::seconds(stream_seconds);
  options.slow_seconds = std::chrono::seconds(slow_seconds);
  options.healthz_period = std::chrono::milliseconds(healthz_period_ms);

  comot::reliability::ScratchDirectory dir("load_bench", "load-bench-token");
  const comot::Result<comot::reliability::LoadResults> results = comot::reliability::RunLoad(options, dir);
  if (!results.ok()) {
    dir.Keep();
    std::fprintf(stderr, "load_bench: %s (comotd's log is in %s)\n", results.status().message().c_str(),
                 dir.path().c_str());
    return 1;
  }
  comot::reliability::PrintLoadReport(options, *results, stdout);
  if (!comot::reliability::HardTargetsMet(*results)) {
    dir.Keep();
    std::printf("comotd's log and database: %s\n", dir.path().c_str());
    return 1;
  }
  return 0;
}
