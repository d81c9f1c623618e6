#include "server/telemetry_service.h"

#include "server/unary_call.h"

namespace comot::server {

grpc::Status TelemetryService::Upload(grpc::ServerContext* context, grpc::ServerReader<v1::TelemetryWindow>* reader,
                                      v1::UploadSummary* response) {
  if (grpc::Status allowed = auth_.Check(api::kUpload.access, *context); !allowed.ok()) return allowed;
  TelemetryApi::Upload upload(api_);
  for (v1::TelemetryWindow window; reader->Read(&window);) upload.Add(window);
  // What was read is stored even when the client went away mid-stream (each window is judged on its
  // own); it simply gets no summary.
  *response = upload.Finish();
  if (context->IsCancelled()) return grpc::Status(grpc::StatusCode::CANCELLED, "the client cancelled the upload");
  return grpc::Status::OK;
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
