// comot.v1.TelemetryService over gRPC. Upload reads the client's stream of windows, judges each on
// its own (TelemetryApi::Upload) and answers with one summary when the client half-closes; only a
// missing or wrong token fails the stream as a whole.
#pragma once

#include "comot/v1/telemetry.grpc.pb.h"
#include "server/auth.h"
#include "server/telemetry_api.h"

namespace comot::server {

class TelemetryService final : public v1::TelemetryService::Service {
 public:
  TelemetryService(TelemetryApi& api, const Authenticator& auth) : api_(api), auth_(auth) {}

  grpc::Status Upload(grpc::ServerContext* context, grpc::ServerReader<v1::TelemetryWindow>* reader,
                      v1::UploadSummary* response) override;
  grpc::Status UploadWindow(grpc::ServerContext* context, const v1::TelemetryWindow* request,
                            v1::WindowAck* response) override;
  grpc::Status GetSender(grpc::ServerContext* context, const v1::GetSenderRequest* request,
                         v1::Sender* response) override;

 private:
  TelemetryApi& api_;
  const Authenticator& auth_;
};

}  // namespace comot::server
