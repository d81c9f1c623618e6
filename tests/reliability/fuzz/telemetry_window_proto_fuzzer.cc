// libFuzzer target: a telemetry window as the protobuf bytes a gRPC client sends to
// TelemetryService.UploadWindow or in an Upload stream, parsed as comot.v1.TelemetryWindow the way
// gRPC hands it to the service, then judged as the server judges it before storing
// (window_pipeline.h), and the acknowledgement serialised as the stream's summary carries it. Bytes
// that do not parse, and windows the server rejects, are answers; a crash, a sanitizer report, a
// leak, a hang or a broken property is a finding.
#include <cstddef>
#include <cstdint>

#include "tests/reliability/fuzz/window_pipeline.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  comot::v1::TelemetryWindow window;
  if (!window.ParseFromArray(data, static_cast<int>(size))) return 0;
  comot::v1::WindowAck ack;
  (void)comot::fuzz::AcknowledgeAsServer(window, &ack);
  (void)ack.SerializeAsString();
  return 0;
}
