// comot.v1.TelemetryService over gRPC. Upload reads the client's stream of windows, judges each on
// its own (TelemetryApi::Upload) and answers with one summary when the client half-closes; only a
// missing or wrong token, a message that is not a TelemetryWindow, or the stream limits
// (stream_limits.h) fail the stream as a whole. Upload is a callback reactor (stream_reactor.h):
// the windows are stored on the work pool, one batch at a time, and the next is read only when the
// last is judged, so a stream holds no thread and no more memory than a batch.
#pragma once

#include "comot/v1/telemetry.grpc.pb.h"
#include "server/auth.h"
#include "server/stream_reactor.h"
#include "server/telemetry_api.h"

namespace comot::server {

class TelemetryService final : public v1::TelemetryService::WithRawCallbackMethod_Upload<v1::TelemetryService::Service> {
 public:
  TelemetryService(TelemetryApi& api, const Authenticator& auth, StreamRuntime& streams)
      : api_(api), auth_(auth), streams_(streams) {}

  grpc::ServerReadReactor<grpc::ByteBuffer>* Upload(grpc::CallbackServerContext* context,
                                                    grpc::ByteBuffer* response) override;
  grpc::Status UploadWindow(grpc::ServerContext* context, const v1::TelemetryWindow* request,
                            v1::WindowAck* response) override;
  grpc::Status GetSender(grpc::ServerContext* context, const v1::GetSenderRequest* request,
                         v1::Sender* response) override;

 private:
  TelemetryApi& api_;
  const Authenticator& auth_;
  StreamRuntime& streams_;
};

}  // namespace comot::server
