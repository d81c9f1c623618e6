#include "server/gateway_service.h"

#include <deque>
#include <optional>
#include <variant>

#include <spdlog/spdlog.h>

#include "server/gateway_conversion.h"
#include "server/unary_call.h"

namespace comot::server {
namespace {

// Windows stored in one transaction at most; messages read ahead of the store, and answers not yet
// taken by the gateway, at most: beyond them the stream stops reading, and a gateway faster than the
// store waits in gRPC's flow control, not in the server's memory.
constexpr size_t kMaxBatch = 256;
constexpr size_t kMaxReceived = 1024;
constexpr size_t kMaxUnsent = 1024;

// One registered gateway's connection (see the header): its session keeps the run's rules
// (server/core/gateway_hub.h); this reactor moves messages between it and the stream.
class ConnectReactor final : public StreamReactor<grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>> {
 public:
  ConnectReactor(StreamRuntime& streams, const Authenticator& auth, grpc::CallbackServerContext* context,
                 ServiceCore& core, TelemetryApi& telemetry)
      : StreamReactor(streams, auth, api::kConnect, context, /*time_limited=*/false), core_(core),
        telemetry_(telemetry) {
    if (refused()) return;
    {
      std::lock_guard lock(mutex_);
      ExpectClientLocked(true);  // until its register
      StartRead(&bytes_);
    }
    BeginTicking();
  }

  void OnReadDone(bool ok) override {
    std::lock_guard lock(mutex_);
    reading_ = false;
    if (ending_locked()) return;
    if (!ok) {
      if (!session_) return EndLocked(grpc::Status(grpc::StatusCode::CANCELLED, "the gateway sent no register"));
      reading_done_ = true;
      return StoreOrEndLocked();
    }
    ++received_count_;
    v1::GatewayMessage message;
    if (!ParseRaw(bytes_, &message)) {
      outcome_ = NotAValidMessage(api::kConnect, received_count_, message);
      if (!session_) return EndLocked(outcome_);
      reading_done_ = true;
      return StoreOrEndLocked();
    }
    if (!session_) return RegisterLocked(std::move(message));
    if (!message.has_window() && !message.has_run_result()) {
      outcome_ = grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, message.has_register_()
                                                                         ? "register may be sent only once, first"
                                                                         : "empty GatewayMessage");
      reading_done_ = true;
      return StoreOrEndLocked();
    }
    received_.push_back(std::move(message));
    StoreOrEndLocked();
    ReadLocked();
  }

 private:
  void RegisterLocked(v1::GatewayMessage first) {
    ExpectClientLocked(false);
    if (!first.has_register_()) {
      return EndLocked(
          grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "the first message of Connect must be register"));
    }
    Result<GatewayRegistration> registration = RegistrationFromProto(first.register_());
    if (!registration.ok()) return EndLocked(ToGrpcStatus(registration.status()));
    PostWorkLocked([this, registration = std::move(*registration), software = first.register_().software()] {
      Result<std::shared_ptr<GatewaySession>> session = core_.gateways().Register(registration);
      Result<std::optional<std::int64_t>> last =
          session.ok() ? core_.telemetry().LastSequence(registration.gateway_id)
                       : Result<std::optional<std::int64_t>>(session.status());
      std::lock_guard lock(mutex_);
      if (!last.ok()) return EndLocked(ToGrpcStatus(last.status()));
      session_ = std::move(*session);
      v1::ServerMessage registered;
      registered.mutable_registered()->set_last_acknowledged_sequence(static_cast<std::uint64_t>(last->value_or(0)));
      SendLocked(registered);
      spdlog::info("gateway {} connected: platform {}, {} robots ({})", registration.gateway_id, registration.platform,
                   registration.robots, software);
      ReadLocked();
    });
  }

  // Reads on while the store and the gateway keep up.
  void ReadLocked() {
    if (reading_ || reading_done_ || ending_locked()) return;
    if (received_.size() >= kMaxReceived || unsent_locked() >= kMaxUnsent) return;  // StoreOrEndLocked resumes
    reading_ = true;
    StartRead(&bytes_);
  }

  // Hands what was read to the store, one batch at a time and in arrival order; once the reading
  // side has ended and everything read is stored, the session closes and the call ends.
  void StoreOrEndLocked() {
    if (storing_) return;
    if (received_.empty()) {
      if (reading_done_) {
        if (outcome_.ok() && context_->IsCancelled()) {
          outcome_ = grpc::Status(grpc::StatusCode::CANCELLED, "connection ended");
        }
        EndLocked(outcome_);
      }
      return;
    }
    storing_ = true;
    std::vector<v1::GatewayMessage> batch;
    while (!received_.empty() && batch.size() < kMaxBatch) {
      const bool result = received_.front().has_run_result();
      if (result && !batch.empty()) break;
      batch.push_back(std::move(received_.front()));
      received_.pop_front();
      if (result) break;
    }
    PostWorkLocked([this, batch = std::move(batch)]() mutable {
      std::vector<v1::ServerMessage> answers = Store(batch);
      std::lock_guard lock(mutex_);
      storing_ = false;
      for (const v1::ServerMessage& answer : answers) SendLocked(answer);
      StoreOrEndLocked();
      ReadLocked();
    });
  }

  // Windows that arrived together are stored in one transaction (a group commit — one fsync for the
  // lot, so a gateway streaming at full speed is not held to the disk's fsync rate) and acknowledged;
  // a RunResult is handled after the windows before it.
  std::vector<v1::ServerMessage> Store(std::vector<v1::GatewayMessage>& batch) {
    std::vector<v1::ServerMessage> answers;
    if (batch.front().has_run_result()) {
      // A run nobody waits for any more (it timed out, its job was cancelled) is normal; the gateway
      // needs no answer to a RunResult.
      if (Status reported = session_->ReportRun(RunResultFromProto(batch.front().run_result())); !reported.ok()) {
        spdlog::debug("gateway {}: run result not used: {}", session_->registration().gateway_id, reported.message());
      }
      return answers;
    }
    std::vector<v1::TelemetryWindow> windows;
    windows.reserve(batch.size());
    for (v1::GatewayMessage& message : batch) windows.push_back(std::move(*message.mutable_window()));
    for (v1::WindowAck& ack : telemetry_.Acknowledge(windows, *session_)) {
      *answers.emplace_back().mutable_ack() = std::move(ack);
    }
    return answers;
  }

  // The run jobs and cancellations the hub has for this gateway, sent as they come; when the server
  // ends the session (shutdown, or a newer connection of the same gateway) the call ends too.
  void TickLocked(std::chrono::steady_clock::time_point) override {
    if (!session_ || reading_done_) return;
    if (session_->closed()) {
      reading_done_ = true;
      outcome_ = grpc::Status(grpc::StatusCode::CANCELLED,
                                 "the server ended this gateway's session (it is stopping, or a newer connection "
                                 "of the same gateway took over)");
      return EndNowLocked(outcome_);
    }
    while (std::optional<GatewayCommand> command = session_->NextCommand(std::chrono::milliseconds(0))) {
      v1::ServerMessage message;
      if (const RunJob* job = std::get_if<RunJob>(&*command)) {
        ToProto(*job, message.mutable_run_job());
      } else {
        const RunCancellation& cancellation = std::get<RunCancellation>(*command);
        spdlog::info("gateway {}: stopping run {}: {}", session_->registration().gateway_id, cancellation.run_id,
                     cancellation.reason);
        ToProto(cancellation, message.mutable_cancel_run());
      }
      SendLocked(message);
    }
  }

  // The pending read fails and the reading side's end closes the session.
  void CancelledLocked() override {}

  // The session is closed however the call ends, so runs waiting on this gateway fail at once.
  void EndingLocked() override {
    if (!session_) return;
    session_->Close();
    spdlog::info("gateway {} disconnected", session_->registration().gateway_id);
  }

  ServiceCore& core_;
  TelemetryApi& telemetry_;
  grpc::ByteBuffer bytes_;
  bool reading_ = true;
  bool reading_done_ = false;
  int received_count_ = 0;
  std::shared_ptr<GatewaySession> session_;  // once registered
  std::deque<v1::GatewayMessage> received_;  // read, not yet handed to the store
  bool storing_ = false;
  grpc::Status outcome_;  // what the call ends with once the store has caught up
};

}  // namespace

grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* GatewayService::Connect(
    grpc::CallbackServerContext* context) {
  return new ConnectReactor(streams_, auth_, context, core_, telemetry_);
}

grpc::Status GatewayService::ListGateways(grpc::ServerContext* context, const v1::ListGatewaysRequest* request,
                                          v1::ListGatewaysResponse* response) {
  return ServeUnary(auth_, api::kListGateways, *context, api_, &GatewayApi::ListGateways, *request, response);
}

}  // namespace comot::server
