// TelemetryService's calls over the service core's TelemetryIngestor, without gRPC: the unary
// UploadWindow handler (shared with its HTTP twin), the batching behind the client-streamed Upload,
// and the per-window verdict a gateway's Connect stream acknowledges with.
//
// Windows the wire form already rules out (telemetry_conversion.h) never reach the core; they are
// reported to the CoreObserver here so comot_telemetry_windows_total counts every rejection.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <grpcpp/support/status.h>

#include "comot/v1/telemetry.pb.h"
#include "server/core/core_observer.h"
#include "server/core/service_core.h"

namespace comot::server {

class TelemetryApi {
 public:
  TelemetryApi(ServiceCore& core, CoreObserver& observer) : core_(core), observer_(observer) {}

  // A rejected window is the error status; a duplicate is OK with result DUPLICATE.
  grpc::Status UploadWindow(const v1::TelemetryWindow& request, v1::WindowAck* response);
  grpc::Status GetSender(const v1::GetSenderRequest& request, v1::Sender* response);

  // Windows a gateway streamed that arrived together, stored through its session in one transaction
  // (a group commit: one fsync for all of them, not one each): one ack per window, in order, always
  // a verdict, never an error.
  std::vector<v1::WindowAck> Acknowledge(std::span<const v1::TelemetryWindow> windows, GatewaySession& session);

  // The windows of one Upload stream, judged each on its own and stored in batches as they arrive
  // (one transaction per batch: far fewer fsyncs than one per window, and bounded memory however long
  // the stream).
  class Upload {
   public:
    explicit Upload(TelemetryApi& api) : api_(api) {}
    void Add(const v1::TelemetryWindow& window);
    // Stores what is left and summarises the stream.
    v1::UploadSummary Finish();

   private:
    void Flush();

    TelemetryApi& api_;
    std::vector<TelemetryWindowInput> batch_;
    // One per window of the batch, in arrival order: set for a window refused before the core.
    std::vector<std::optional<v1::WindowAck>> refused_;
    std::int64_t batch_robot_frames_ = 0;
    std::optional<std::string> sender_;  // the first window's gateway_id
    v1::UploadSummary summary_;
  };

 private:
  void ReportRefused(const v1::TelemetryWindow& window);

  ServiceCore& core_;
  CoreObserver& observer_;
};

}  // namespace comot::server
