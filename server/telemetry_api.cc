#include "server/telemetry_api.h"

#include "server/grpc_status.h"
#include "server/telemetry_conversion.h"
#include "storage/validation.h"

namespace comot::server {
namespace {

// A batch is stored once it holds this many windows or robot-frames.
constexpr size_t kBatchWindows = 64;
constexpr std::int64_t kBatchRobotFrames = 1 << 16;

std::int64_t RobotFrames(const TelemetryWindowInput& window) {
  return window.frames.empty() ? 0
                               : static_cast<std::int64_t>(window.frames.size() * window.frames.front().swarm.size());
}

void Count(const v1::WindowAck& ack, v1::UploadSummary* summary) {
  switch (ack.result()) {
    case v1::WindowAck::ACCEPTED: summary->set_accepted(summary->accepted() + 1); break;
    case v1::WindowAck::DUPLICATE: summary->set_duplicates(summary->duplicates() + 1); break;
    default: summary->set_rejected(summary->rejected() + 1); break;
  }
}

}  // namespace

void TelemetryApi::ReportRefused(const v1::TelemetryWindow& window) {
  const int frames = window.frames_size();
  observer_.OnWindowIngested(WindowOutcome::kRejected, frames, frames == 0 ? 0 : window.frames(0).robots_size());
}

grpc::Status TelemetryApi::UploadWindow(const v1::TelemetryWindow& request, v1::WindowAck* response) {
  Result<TelemetryWindowInput> input = WindowFromProto(request);
  if (!input.ok()) {
    ReportRefused(request);
    return ToGrpcStatus(input.status());
  }
  Result<WindowReceipt> receipt = core_.telemetry().IngestWindow(*input);
  if (!receipt.ok()) return ToGrpcStatus(receipt.status());
  ToProto(*receipt, response);
  return grpc::Status::OK;
}

grpc::Status TelemetryApi::GetSender(const v1::GetSenderRequest& request, v1::Sender* response) {
  if (Status valid = ValidateIdentifier("gateway_id", request.gateway_id()); !valid.ok()) return ToGrpcStatus(valid);
  Result<std::optional<std::int64_t>> last = core_.telemetry().LastSequence(request.gateway_id());
  if (!last.ok()) return ToGrpcStatus(last.status());
  response->set_gateway_id(request.gateway_id());
  response->set_last_sequence(static_cast<std::uint64_t>(last->value_or(0)));
  return grpc::Status::OK;
}

std::vector<v1::WindowAck> TelemetryApi::Acknowledge(std::span<const v1::TelemetryWindow> windows,
                                                    GatewaySession& session) {
  std::vector<v1::WindowAck> acks(windows.size());
  std::vector<TelemetryWindowInput> batch;
  std::vector<size_t> position;  // of each batch entry among `windows`
  for (size_t i = 0; i < windows.size(); ++i) {
    Result<TelemetryWindowInput> input = WindowFromProto(windows[i]);
    if (!input.ok()) {
      ReportRefused(windows[i]);
      RejectedAck(windows[i], input.status(), &acks[i]);
      continue;
    }
    batch.push_back(std::move(*input));
    position.push_back(i);
  }
  if (batch.empty()) return acks;
  const std::vector<WindowReceipt> receipts = session.StoreWindows(std::move(batch), core_.telemetry());
  for (size_t k = 0; k < receipts.size(); ++k) ToProto(receipts[k], &acks[position[k]]);
  return acks;
}

void TelemetryApi::Upload::Add(const v1::TelemetryWindow& window) {
  if (!sender_) sender_ = window.gateway_id();
  Result<TelemetryWindowInput> input = WindowFromProto(window);
  if (input.ok()) {
    batch_robot_frames_ += RobotFrames(*input);
    batch_.push_back(std::move(*input));
    refused_.emplace_back();
  } else {
    api_.ReportRefused(window);
    v1::WindowAck ack;
    RejectedAck(window, input.status(), &ack);
    refused_.push_back(std::move(ack));
  }
  if (refused_.size() >= kBatchWindows || batch_robot_frames_ >= kBatchRobotFrames) Flush();
}

void TelemetryApi::Upload::Flush() {
  const std::vector<WindowReceipt> receipts =
      batch_.empty() ? std::vector<WindowReceipt>() : api_.core_.telemetry().IngestBatch(batch_);
  size_t next_receipt = 0;
  for (std::optional<v1::WindowAck>& refused : refused_) {
    v1::WindowAck* ack = summary_.add_acks();
    if (refused) {
      *ack = std::move(*refused);
    } else {
      ToProto(receipts[next_receipt++], ack);
    }
    Count(*ack, &summary_);
  }
  batch_.clear();
  refused_.clear();
  batch_robot_frames_ = 0;
}

v1::UploadSummary TelemetryApi::Upload::Finish() {
  Flush();
  if (sender_) {
    // What the sender may drop from its buffer: whatever the store holds, from this stream or before.
    Result<std::optional<std::int64_t>> last = api_.core_.telemetry().LastSequence(*sender_);
    if (last.ok() && last->has_value()) summary_.set_last_acknowledged_sequence(static_cast<std::uint64_t>(**last));
  }
  return std::move(summary_);
}

}  // namespace comot::server
