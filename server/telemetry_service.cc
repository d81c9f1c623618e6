#include "server/telemetry_service.h"

#include <optional>

#include "server/unary_call.h"

namespace comot::server {
namespace {

class UploadReactor final : public StreamReactor<grpc::ServerReadReactor<grpc::ByteBuffer>> {
 public:
  UploadReactor(StreamRuntime& streams, const Authenticator& auth, grpc::CallbackServerContext* context,
                TelemetryApi& api, grpc::ByteBuffer* response)
      : StreamReactor(streams, auth, api::kUpload, context, /*time_limited=*/true), upload_(api), response_(response) {
    if (refused()) return;
    {
      std::lock_guard lock(mutex_);
      ReadNextLocked();
    }
    BeginTicking();
  }

  void OnReadDone(bool ok) override {
    std::lock_guard lock(mutex_);
    ExpectClientLocked(false);
    if (ending_locked() || summarising_) return;
    if (!ok) return SummariseLocked(grpc::Status::OK);
    ++received_;
    if (!ParseRaw(bytes_, &window_)) return SummariseLocked(NotAValidMessage(api::kUpload, received_, window_));
    adding_ = true;
    PostWorkLocked([this] {
      upload_.Add(window_);
      std::lock_guard judged(mutex_);
      adding_ = false;
      if (timed_out_) return SummariseLocked(*timed_out_);
      if (!ending_locked()) ReadNextLocked();
    });
  }

 private:
  void CancelledLocked() override {}  // the pending read fails, and Summarise ends the call

  // What the stream sent before its time ran out is stored, once the window being judged is.
  void TimedOutLocked(grpc::Status status) override {
    if (summarising_ || timed_out_) return;
    if (adding_) {
      timed_out_ = std::move(status);
      return;
    }
    SummariseLocked(std::move(status));
  }

  void SummariseLocked(grpc::Status status) {
    summarising_ = true;
    ExpectClientLocked(false);
    PostWorkLocked([this, status = std::move(status)] { Summarise(status); });
  }

  void ReadNextLocked() {
    ExpectClientLocked(true);
    StartRead(&bytes_);
  }

  // What was read is stored even when the client went away mid-stream, sent something that is not a
  // window or ran out of time (each window is judged on its own); only a completed stream gets the
  // summary.
  void Summarise(grpc::Status status) {
    const v1::UploadSummary summary = upload_.Finish();
    std::lock_guard lock(mutex_);
    if (status.ok() && context_->IsCancelled()) {
      status = grpc::Status(grpc::StatusCode::CANCELLED, "the client cancelled the upload");
    }
    if (status.ok()) *response_ = SerializeRaw(summary);
    EndLocked(std::move(status));
  }

  TelemetryApi::Upload upload_;  // touched only by the one task in flight
  grpc::ByteBuffer* const response_;
  grpc::ByteBuffer bytes_;
  v1::TelemetryWindow window_;
  int received_ = 0;
  bool adding_ = false;       // a window is being judged
  bool summarising_ = false;  // the rest is being stored; the call ends after
  std::optional<grpc::Status> timed_out_;  // a time limit passed while a window was being judged
};

}  // namespace

grpc::ServerReadReactor<grpc::ByteBuffer>* TelemetryService::Upload(grpc::CallbackServerContext* context,
                                                                    grpc::ByteBuffer* response) {
  return new UploadReactor(streams_, auth_, context, api_, response);
}

grpc::Status TelemetryService::UploadWindow(grpc::ServerContext* context, const v1::TelemetryWindow* request,
                                            v1::WindowAck* response) {
  return ServeUnary(auth_, api::kUploadWindow, *context, api_, &TelemetryApi::UploadWindow, *request, response);
}

grpc::Status TelemetryService::GetSender(grpc::ServerContext* context, const v1::GetSenderRequest* request,
                                         v1::Sender* response) {
  return ServeUnary(auth_, api::kGetSender, *context, api_, &TelemetryApi::GetSender, *request, response);
}

}  // namespace comot::server
