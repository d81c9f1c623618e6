#include "tests/reliability/harness/load_report.h"

#include <algorithm>
#include <string>
#include <vector>

#include "engine/common/quantile.h"

namespace comot::reliability {
namespace {

struct Row {
  std::string what, measured, target, verdict;
};

std::string Format(const char* format, auto... values) {
  char text[512];
  std::snprintf(text, sizeof text, format, values...);
  return text;
}

std::string Verdict(bool met) { return met ? "ok" : "MISSED"; }

std::string LatencyFigures(const Latencies& l) {
  return Format("p50 %.1f, p99 %.1f, max %.1f ms (%llu calls, %llu failed)", l.p50(), l.p99(), l.max(),
                static_cast<unsigned long long>(l.calls()), static_cast<unsigned long long>(l.failures));
}

bool HealthzMet(const Latencies& l) { return l.failures == 0 && !l.ms.empty() && l.max() <= kHealthzTargetMs; }

void Print(const std::vector<Row>& rows, std::FILE* out) {
  size_t what = 0, measured = 0, target = 0;
  for (const Row& row : rows) {
    what = std::max(what, row.what.size());
    measured = std::max(measured, row.measured.size());
    target = std::max(target, row.target.size());
  }
  for (const Row& row : rows) {
    std::fprintf(out, "%-*s  %-*s  %-*s  %s\n", static_cast<int>(what), row.what.c_str(), static_cast<int>(measured),
                 row.measured.c_str(), static_cast<int>(target), row.target.c_str(), row.verdict.c_str());
  }
}

}  // namespace

bool HardTargetsMet(const LoadResults& results) {
  return results.streams.refused() == 0 && results.streams.stored.ok() && results.exit_code == 0;
}

void PrintLoadReport(const LoadOptions& options, const LoadResults& results, std::FILE* out) {
  const StreamPhase& streams = results.streams;
  const SlowPhase& slow = results.slow;
  const StoredOnce& stored = streams.stored;
  std::fprintf(out,
               "comotd under load: %d streams (%d Connect, %d Upload) for %lld s at %.1f windows/s each, %d-frame "
               "Sphero windows; then %d slow HTTP connections for %lld s; seed %llu; open-file limit %d\n",
               options.streams, streams.connect_streams, streams.upload_streams,
               static_cast<long long>(options.stream_seconds.count()), options.windows_per_second, kWindowTicks,
               options.slow_connections, static_cast<long long>(options.slow_seconds.count()),
               static_cast<unsigned long long>(options.seed), results.open_file_limit);
  std::vector<Row> rows;
  rows.push_back({"what", "measured", "target", ""});
  const std::string refusal = streams.first_refusal();
  rows.push_back({"streams refused",
                  Format("%llu of %zu over %.1f s", static_cast<unsigned long long>(streams.refused()),
                         streams.streams.size(), streams.seconds) +
                      (refusal.empty() ? "" : " (first: " + refusal + ")"),
                  "0", Verdict(streams.refused() == 0)});
  rows.push_back({"windows sent / acknowledged / rejected",
                  Format("%llu / %llu / %llu", static_cast<unsigned long long>(streams.sent()),
                         static_cast<unsigned long long>(streams.acknowledged()),
                         static_cast<unsigned long long>(streams.rejected())),
                  "", ""});
  std::string stored_figures =
      Format("%lld stored: %llu lost, %lld doubled (+) or missing (-), %llu stored unacknowledged",
             static_cast<long long>(stored.stored), static_cast<unsigned long long>(stored.lost),
             static_cast<long long>(stored.doubled_or_missing()),
             static_cast<unsigned long long>(stored.stored_unacknowledged));
  for (const std::string& problem : stored.problems) stored_figures += "; " + problem;
  rows.push_back({"acknowledged windows stored (API)", stored_figures, "each exactly once", Verdict(stored.ok())});
  rows.push_back(
      {"Tune, another client, back to back", LatencyFigures(streams.tune), Format("p99 <= %.0f ms", kTuneP99TargetMs),
       Verdict(streams.tune.failures == 0 && !streams.tune.ms.empty() && streams.tune.p99() <= kTuneP99TargetMs)});
  rows.push_back({Format("/healthz every %lld ms, streams", static_cast<long long>(options.healthz_period.count())),
                  LatencyFigures(streams.healthz), Format("max <= %.0f ms", kHealthzTargetMs),
                  Verdict(HealthzMet(streams.healthz))});
  rows.push_back({"/healthz, slow HTTP connections", LatencyFigures(slow.healthz),
                  Format("max <= %.0f ms", kHealthzTargetMs), Verdict(HealthzMet(slow.healthz))});
  const std::vector<double> closes = slow.close_times();
  rows.push_back({"slow connections closed by the server",
                  Format("%zu of the %d connected", closes.size(), slow.connected()) +
                      (closes.empty() ? std::string()
                                      : Format(": first %.1f s, median %.1f s, last %.1f s after opening",
                                               closes.front(), Quantile(closes, 0.5), closes.back())),
                  "its --http-request-timeout", ""});
  rows.push_back(
      {"server RSS (VmRSS)",
       Format("start %.1f MiB, peak %.1f streams, %.1f slow HTTP; VmHWM %.1f MiB", results.server_at_start.rss_mib,
              streams.server.rss_mib, slow.server.rss_mib, results.server_at_end.hwm_mib),
       "bounded, stated", ""});
  rows.push_back({"server threads",
                  Format("start %d, peak %d streams, %d slow HTTP", results.server_at_start.threads,
                         streams.server.threads, slow.server.threads),
                  "", ""});
  rows.push_back({"comotd on SIGTERM at the end", Format("exit %d", results.exit_code), "exit 0",
                  Verdict(results.exit_code == 0)});
  Print(rows, out);
  std::fprintf(out, "hard targets (no refused stream, every acknowledged window once, clean stop): %s\n",
               HardTargetsMet(results) ? "met" : "FAILED");
}

}  // namespace comot::reliability
