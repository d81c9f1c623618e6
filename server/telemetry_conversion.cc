#include "server/telemetry_conversion.h"

#include <limits>

#include "server/types_conversion.h"

namespace comot::server {

Result<TelemetryWindowInput> WindowFromProto(const v1::TelemetryWindow& window) {
  TelemetryWindowInput input;
  input.gateway_id = window.gateway_id();
  if (window.sequence() > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max())) {
    return Status::InvalidArgument("sequence " + std::to_string(window.sequence()) + " is beyond 2^63 - 1");
  }
  input.sequence = static_cast<std::int64_t>(window.sequence());
  input.platform = window.platform();
  if (window.has_behaviour_id()) input.behaviour_id = window.behaviour_id();
  if (window.has_params()) {
    Result<SwarmParams> params = ParamsFromProto(window.params(), "params");
    if (!params.ok()) return params.status();
    input.params = *params;
  }
  if (window.has_label()) {
    Result<std::string> label = LabelFromProto(window.label(), "label");
    if (!label.ok()) return label.status();
    input.label = std::move(*label);
  }
  input.frames = FramesFromProto(window.frames());
  return input;
}

void ToProto(const WindowReceipt& receipt, v1::WindowAck* out) {
  out->set_gateway_id(receipt.gateway_id);
  out->set_sequence(static_cast<std::uint64_t>(receipt.sequence));
  switch (receipt.outcome) {
    case WindowOutcome::kAccepted: out->set_result(v1::WindowAck::ACCEPTED); break;
    case WindowOutcome::kDuplicate: out->set_result(v1::WindowAck::DUPLICATE); break;
    case WindowOutcome::kRejected:
      out->set_result(v1::WindowAck::REJECTED);
      out->set_message(receipt.rejection.message());
      break;
  }
  out->set_behaviour_id(receipt.behaviour_id);
}

void RejectedAck(const v1::TelemetryWindow& window, const Status& why, v1::WindowAck* out) {
  out->set_gateway_id(window.gateway_id());
  out->set_sequence(window.sequence());
  out->set_result(v1::WindowAck::REJECTED);
  out->set_message(why.message());
}

}  // namespace comot::server
