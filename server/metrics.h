// ServerMetrics: everything comotd exposes at /metrics, in Prometheus naming — prefix `comot_`,
// base units (seconds), `_total` for counters, histograms for latencies. Labels have small, fixed
// value sets (method names, status codes, platforms, labels, states): never a robot, gateway or job
// id, so series stay few however many robots report.
//
//   comot_build_info{version}                          gauge, always 1
//   comot_requests_total{method,code,transport}        counter; transport is "grpc" or "http"
//   comot_request_duration_seconds{method,transport}   histogram
//   comot_telemetry_windows_total{result}              counter; accepted | duplicate | rejected
//   comot_telemetry_frames_total                       counter; frames of accepted windows
//   comot_tune_duration_seconds                        histogram
//   comot_tune_steps                                   histogram
//   comot_library_version{platform}                    gauge; the active version
//   comot_library_behaviours{platform,label}           gauge; the active library's behaviours by label
//   comot_jobs{state}                                  gauge; jobs by state
//   comot_gateways_connected{platform}                 gauge; gateways connected now, every platform
//   comot_grpc_streams_open{caller}                    gauge; long-lived gRPC calls open, "token"/"anonymous"
//   process_cpu_seconds_total, process_resident_memory_bytes, … (process_metrics.h)
//
// `method` is the gRPC method ("comot.v1.LibraryService/GetPlatform") on both transports, so an
// HTTP route and its gRPC twin share series apart from `transport`.
//
// Thread-safe: every member may be called from any thread.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include <grpcpp/support/status.h>
#include <prometheus/counter.h>
#include <prometheus/family.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>

namespace comot::server {

enum class Transport { kGrpc, kHttp };

enum class WindowResult { kAccepted, kDuplicate, kRejected };

class ServerMetrics {
 public:
  // `version` is the comotd version reported by comot_build_info.
  explicit ServerMetrics(std::string_view version);

  ServerMetrics(const ServerMetrics&) = delete;
  ServerMetrics& operator=(const ServerMetrics&) = delete;

  // One finished call: `method` as above, its status code and wall-clock duration.
  void RecordRequest(Transport transport, std::string_view method, grpc::StatusCode code,
                     double seconds);

  // One telemetry window judged; `frames` counts only for accepted windows.
  void RecordTelemetryWindow(WindowResult result, uint64_t frames);

  // One Tune call (or TuneLive session) that produced a configuration.
  void RecordTune(double seconds, uint32_t steps);

  void SetLibraryVersion(const std::string& platform, int64_t version);
  // The behaviours the platform's active library was built from; `label` is "random" or "collective"
  // (a library is built from labelled behaviours only).
  void SetLibraryBehaviours(const std::string& platform, const std::string& label, uint64_t count);
  // `state` is "queued", "running", "succeeded", "failed" or "cancelled".
  void SetJobs(const std::string& state, uint64_t count);
  void SetGatewaysConnected(const std::string& platform, uint64_t count);
  // Connect, Upload, WatchJob and TuneLive calls open now (stream_limits.h); `caller` is "token" or
  // "anonymous".
  void SetStreamsOpen(const std::string& caller, uint64_t count);

  // Runs at the start of every Serialize, for values cheapest read when scraped (connected gateways).
  void SetBeforeScrape(std::function<void()> refresh);

  // The Prometheus text exposition format (version 0.0.4) of every metric.
  std::string Serialize() const;

  // For registering further metrics next to these.
  prometheus::Registry& registry() { return *registry_; }

 private:
  std::shared_ptr<prometheus::Registry> registry_;
  prometheus::Family<prometheus::Counter>& requests_;
  prometheus::Family<prometheus::Histogram>& request_duration_;
  prometheus::Family<prometheus::Counter>& telemetry_windows_;
  prometheus::Counter& telemetry_frames_;
  prometheus::Histogram& tune_duration_;
  prometheus::Histogram& tune_steps_;
  prometheus::Family<prometheus::Gauge>& library_version_;
  prometheus::Family<prometheus::Gauge>& library_behaviours_;
  prometheus::Family<prometheus::Gauge>& jobs_;
  prometheus::Family<prometheus::Gauge>& gateways_connected_;
  prometheus::Family<prometheus::Gauge>& streams_open_;
  std::function<void()> before_scrape_;
};

}  // namespace comot::server
