#include "tests/reliability/harness/telemetry_streams.h"

#include <thread>

#include "comot/v1/gateway.grpc.pb.h"
#include "comot/v1/telemetry.grpc.pb.h"
#include "tests/reliability/harness/comot_api.h"

namespace comot::reliability {
namespace {

using Clock = std::chrono::steady_clock;

// Long enough for the planned stream and a server that is slow to answer, short enough that a
// server that never answers ends the call instead of hanging the run.
std::unique_ptr<grpc::ClientContext> StreamContext(const StreamEndpoint& endpoint, const StreamPace& pace) {
  return CallContext(endpoint.token, pace.first_after + pace.duration + std::chrono::seconds(60));
}

// The moments the pace sets for writing, from the call's opening; writes `write(sequence)` at each
// until one fails or the duration is up, and counts them in `outcome`.
template <typename Write>
void WritePaced(const StreamPace& pace, Clock::time_point opened, StreamOutcome& outcome, Write&& write) {
  const auto period =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / pace.windows_per_second));
  for (auto next = opened + pace.first_after; next < opened + pace.duration; next += period) {
    std::this_thread::sleep_until(next);
    if (!write(outcome.first_sequence + outcome.sent)) return;
    ++outcome.sent;
  }
}

void Count(const v1::WindowAck& ack, StreamOutcome& outcome) {
  if (ack.result() == v1::WindowAck::ACCEPTED || ack.result() == v1::WindowAck::DUPLICATE) {
    outcome.acknowledged.push_back(ack.sequence());
  } else {
    ++outcome.rejected;
  }
}

}  // namespace

StreamOutcome RunUploadStream(const StreamEndpoint& endpoint, const std::string& gateway_id,
                              std::uint64_t first_sequence, const StreamPace& pace) {
  StreamOutcome outcome;
  outcome.gateway_id = gateway_id;
  outcome.first_sequence = first_sequence;
  auto stub = v1::TelemetryService::NewStub(endpoint.channel);
  auto context = StreamContext(endpoint, pace);
  v1::UploadSummary summary;
  const Clock::time_point opened = Clock::now();
  std::unique_ptr<grpc::ClientWriter<v1::TelemetryWindow>> writer = stub->Upload(context.get(), &summary);
  WritePaced(pace, opened, outcome,
             [&](std::uint64_t sequence) { return writer->Write(endpoint.windows->Window(gateway_id, sequence)); });
  writer->WritesDone();
  outcome.status = writer->Finish();
  outcome.seconds = std::chrono::duration<double>(Clock::now() - opened).count();
  if (outcome.status.ok()) {
    for (const v1::WindowAck& ack : summary.acks()) Count(ack, outcome);
  }
  return outcome;
}

StreamOutcome RunConnectStream(const StreamEndpoint& endpoint, const v1::Register& registration,
                               const StreamPace& pace) {
  StreamOutcome outcome;
  outcome.gateway_id = registration.gateway_id();
  auto stub = v1::GatewayService::NewStub(endpoint.channel);
  auto context = StreamContext(endpoint, pace);
  const Clock::time_point opened = Clock::now();
  std::unique_ptr<grpc::ClientReaderWriter<v1::GatewayMessage, v1::ServerMessage>> stream =
      stub->Connect(context.get());
  v1::GatewayMessage message;
  *message.mutable_register_() = registration;
  v1::ServerMessage answer;
  if (stream->Write(message) && stream->Read(&answer) && answer.has_registered()) {
    outcome.first_sequence = answer.registered().last_acknowledged_sequence() + 1;
    // The server answers each window with its ack; run jobs and cancellations are not for this client.
    WritePaced(pace, opened, outcome, [&](std::uint64_t sequence) {
      *message.mutable_window() = endpoint.windows->Window(registration.gateway_id(), sequence);
      if (!stream->Write(message)) return false;
      while (stream->Read(&answer)) {
        if (answer.has_ack()) {
          Count(answer.ack(), outcome);
          return true;
        }
      }
      return false;
    });
  }
  stream->WritesDone();
  while (stream->Read(&answer)) {
    if (answer.has_ack()) Count(answer.ack(), outcome);
  }
  outcome.status = stream->Finish();
  outcome.seconds = std::chrono::duration<double>(Clock::now() - opened).count();
  return outcome;
}

}  // namespace comot::reliability
