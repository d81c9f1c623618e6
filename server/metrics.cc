#include "server/metrics.h"

#include <prometheus/text_serializer.h>

#include "contract/status_codes.h"
#include "server/process_metrics.h"

namespace comot::server {
namespace {

// From 1 ms unary calls to streams that stay open for minutes.
const prometheus::Histogram::BucketBoundaries kRequestSeconds = {
    0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30, 60, 300};
// CoMoT tunes in milliseconds (README: p99 8.6 ms); the target is p99 ≤ 100 ms.
const prometheus::Histogram::BucketBoundaries kTuneSeconds = {
    0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 10};
// Budgets are 1–100 steps; the paper's tuning takes fewer than 10.
const prometheus::Histogram::BucketBoundaries kTuneSteps = {1, 2, 3, 5, 8, 10, 15, 20, 30, 50, 100};

std::string TransportName(Transport transport) { return transport == Transport::kGrpc ? "grpc" : "http"; }

std::string WindowResultName(WindowResult result) {
  switch (result) {
    case WindowResult::kAccepted: return "accepted";
    case WindowResult::kDuplicate: return "duplicate";
    case WindowResult::kRejected: return "rejected";
  }
  return "rejected";
}

}  // namespace

ServerMetrics::ServerMetrics(std::string_view version)
    : registry_(std::make_shared<prometheus::Registry>()),
      requests_(prometheus::BuildCounter()
                    .Name("comot_requests_total")
                    .Help("Finished calls by method, status code and transport")
                    .Register(*registry_)),
      request_duration_(prometheus::BuildHistogram()
                            .Name("comot_request_duration_seconds")
                            .Help("Wall-clock duration of calls, by method and transport")
                            .Register(*registry_)),
      telemetry_windows_(prometheus::BuildCounter()
                             .Name("comot_telemetry_windows_total")
                             .Help("Telemetry windows received, by result")
                             .Register(*registry_)),
      telemetry_frames_(prometheus::BuildCounter()
                            .Name("comot_telemetry_frames_total")
                            .Help("Frames (all robots at one tick) in accepted telemetry windows")
                            .Register(*registry_)
                            .Add({})),
      tune_duration_(prometheus::BuildHistogram()
                         .Name("comot_tune_duration_seconds")
                         .Help("Wall-clock time spent tuning one configuration")
                         .Register(*registry_)
                         .Add({}, kTuneSeconds)),
      tune_steps_(prometheus::BuildHistogram()
                      .Name("comot_tune_steps")
                      .Help("Tuning steps (boid windows or robot observations) per tune")
                      .Register(*registry_)
                      .Add({}, kTuneSteps)),
      library_version_(prometheus::BuildGauge()
                           .Name("comot_library_version")
                           .Help("Active transfer-library version, by platform")
                           .Register(*registry_)),
      library_behaviours_(prometheus::BuildGauge()
                              .Name("comot_library_behaviours")
                              .Help("Behaviours the platform's active transfer library was built from, by label "
                                    "(random, collective)")
                              .Register(*registry_)),
      jobs_(prometheus::BuildGauge().Name("comot_jobs").Help("Jobs, by state").Register(*registry_)),
      gateways_connected_(prometheus::BuildGauge()
                              .Name("comot_gateways_connected")
                              .Help("Gateways connected now, by platform (0 for a platform without one)")
                              .Register(*registry_)),
      streams_open_(prometheus::BuildGauge()
                        .Name("comot_grpc_streams_open")
                        .Help("Long-lived gRPC calls (Connect, Upload, WatchJob, TuneLive) open now, by caller "
                              "(token, anonymous)")
                        .Register(*registry_)) {
  prometheus::BuildGauge()
      .Name("comot_build_info")
      .Help("comotd build; the value is always 1")
      .Register(*registry_)
      .Add({{"version", std::string(version)}})
      .Set(1);
  for (WindowResult result : {WindowResult::kAccepted, WindowResult::kDuplicate, WindowResult::kRejected}) {
    telemetry_windows_.Add({{"result", WindowResultName(result)}});  // present at 0 from the start
  }
}

void ServerMetrics::RecordRequest(Transport transport, std::string_view method, grpc::StatusCode code,
                                  double seconds) {
  const std::string transport_name = TransportName(transport);
  const std::string method_name(method);
  requests_
      .Add({{"method", method_name}, {"code", std::string(contract::StatusCodeName(code))}, {"transport", transport_name}})
      .Increment();
  request_duration_.Add({{"method", method_name}, {"transport", transport_name}}, kRequestSeconds)
      .Observe(seconds);
}

void ServerMetrics::RecordTelemetryWindow(WindowResult result, uint64_t frames) {
  telemetry_windows_.Add({{"result", WindowResultName(result)}}).Increment();
  if (result == WindowResult::kAccepted) telemetry_frames_.Increment(static_cast<double>(frames));
}

void ServerMetrics::RecordTune(double seconds, uint32_t steps) {
  tune_duration_.Observe(seconds);
  tune_steps_.Observe(steps);
}

void ServerMetrics::SetLibraryVersion(const std::string& platform, int64_t version) {
  library_version_.Add({{"platform", platform}}).Set(static_cast<double>(version));
}

void ServerMetrics::SetLibraryBehaviours(const std::string& platform, const std::string& label,
                                         uint64_t count) {
  library_behaviours_.Add({{"platform", platform}, {"label", label}}).Set(static_cast<double>(count));
}

void ServerMetrics::SetJobs(const std::string& state, uint64_t count) {
  jobs_.Add({{"state", state}}).Set(static_cast<double>(count));
}

void ServerMetrics::SetStreamsOpen(const std::string& caller, uint64_t count) {
  streams_open_.Add({{"caller", caller}}).Set(static_cast<double>(count));
}

void ServerMetrics::SetGatewaysConnected(const std::string& platform, uint64_t count) {
  gateways_connected_.Add({{"platform", platform}}).Set(static_cast<double>(count));
}

void ServerMetrics::SetBeforeScrape(std::function<void()> refresh) { before_scrape_ = std::move(refresh); }

std::string ServerMetrics::Serialize() const {
  if (before_scrape_) before_scrape_();
  std::vector<prometheus::MetricFamily> families = registry_->Collect();
  for (prometheus::MetricFamily& family : ProcessMetricFamilies()) families.push_back(std::move(family));
  return prometheus::TextSerializer().Serialize(families);
}

}  // namespace comot::server
