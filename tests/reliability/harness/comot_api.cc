#include "tests/reliability/harness/comot_api.h"

#include "contract/status_codes.h"

namespace comot::reliability {

std::shared_ptr<grpc::Channel> OwnChannel(const std::string& address) {
  grpc::ChannelArguments arguments;
  arguments.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
  // A comotd killed and started again is back within a second; gRPC's default backoff (up to two
  // minutes) would keep its clients away much longer. (GRPC_ARG_MIN_RECONNECT_BACKOFF_MS stays at its
  // default: gRPC takes it as the connection attempt's timeout, and 100 ms fails handshakes under load.)
  arguments.SetInt(GRPC_ARG_INITIAL_RECONNECT_BACKOFF_MS, 100);
  arguments.SetInt(GRPC_ARG_MAX_RECONNECT_BACKOFF_MS, 1000);
  return grpc::CreateCustomChannel(address, grpc::InsecureChannelCredentials(), arguments);
}

std::unique_ptr<grpc::ClientContext> CallContext(std::string_view token, std::chrono::milliseconds deadline) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + deadline);
  if (!token.empty()) context->AddMetadata("authorization", "Bearer " + std::string(token));
  return context;
}

Status FromGrpc(std::string_view call, const grpc::Status& status) {
  if (status.ok()) return Status::Ok();
  return Status::Internal(std::string(call) + ": " + std::string(contract::StatusCodeName(status.error_code())) + ": " +
                          status.error_message());
}

namespace {

// One unary call: its response, or the failure naming `call`.
template <typename Response, typename Call>
Result<Response> Unary(std::string_view call, Call&& invoke) {
  Response response;
  const grpc::Status status = invoke(&response);
  if (!status.ok()) return FromGrpc(call, status);
  return response;
}

}  // namespace

ComotApi::ComotApi(const std::string& address, std::string token)
    : token_(std::move(token)),
      channel_(OwnChannel(address)),
      library_(v1::LibraryService::NewStub(channel_)),
      telemetry_(v1::TelemetryService::NewStub(channel_)),
      tuning_(v1::TuningService::NewStub(channel_)),
      jobs_(v1::JobService::NewStub(channel_)),
      gateways_(v1::GatewayService::NewStub(channel_)) {}

Result<v1::Platform> ComotApi::GetPlatform(std::string_view platform) {
  v1::GetPlatformRequest request;
  request.set_platform(std::string(platform));
  return Unary<v1::Platform>("GetPlatform",
                             [&](auto* out) { return library_->GetPlatform(Context().get(), request, out); });
}

Result<std::vector<v1::Behaviour>> ComotApi::Behaviours(std::string_view platform) {
  v1::ListBehavioursRequest request;
  request.set_platform(std::string(platform));
  request.set_page_size(1000);
  Result<v1::ListBehavioursResponse> listed = Unary<v1::ListBehavioursResponse>(
      "ListBehaviours", [&](auto* out) { return library_->ListBehaviours(Context().get(), request, out); });
  if (!listed.ok()) return listed.status();
  return std::vector<v1::Behaviour>(listed->behaviours().begin(), listed->behaviours().end());
}

Result<std::uint64_t> ComotApi::LastSequence(const std::string& gateway_id) {
  v1::GetSenderRequest request;
  request.set_gateway_id(gateway_id);
  Result<v1::Sender> sender =
      Unary<v1::Sender>("GetSender", [&](auto* out) { return telemetry_->GetSender(Context().get(), request, out); });
  if (!sender.ok()) return sender.status();
  return sender->last_sequence();
}

Result<v1::UploadSummary> ComotApi::Upload(const std::vector<v1::TelemetryWindow>& windows) {
  v1::UploadSummary summary;
  auto context = Context();
  std::unique_ptr<grpc::ClientWriter<v1::TelemetryWindow>> writer = telemetry_->Upload(context.get(), &summary);
  for (const v1::TelemetryWindow& window : windows) {
    if (!writer->Write(window)) break;
  }
  writer->WritesDone();
  if (const grpc::Status status = writer->Finish(); !status.ok()) return FromGrpc("Upload", status);
  return summary;
}

Result<v1::LibraryVersion> ComotApi::Rebuild(std::string_view platform) {
  v1::RebuildLibraryRequest request;
  request.set_platform(std::string(platform));
  request.set_activate(true);
  return Unary<v1::LibraryVersion>("RebuildLibrary",
                                   [&](auto* out) { return library_->RebuildLibrary(Context().get(), request, out); });
}

Result<v1::LibraryVersion> ComotApi::ActiveLibrary(std::string_view platform) {
  v1::GetLibraryVersionRequest request;
  request.set_platform(std::string(platform));
  request.set_include_library_json(true);
  return Unary<v1::LibraryVersion>(
      "GetLibraryVersion", [&](auto* out) { return library_->GetLibraryVersion(Context().get(), request, out); });
}

Result<v1::TuneResponse> ComotApi::Tune(const v1::TuneRequest& request) {
  return Unary<v1::TuneResponse>("Tune", [&](auto* out) { return tuning_->Tune(Context().get(), request, out); });
}

Result<v1::Job> ComotApi::Grow(const v1::GrowLibraryRequest& request) {
  return Unary<v1::Job>("GrowLibrary", [&](auto* out) { return library_->GrowLibrary(Context().get(), request, out); });
}

Result<v1::Job> ComotApi::GetJob(const std::string& job_id) {
  v1::GetJobRequest request;
  request.set_job_id(job_id);
  return Unary<v1::Job>("GetJob", [&](auto* out) { return jobs_->GetJob(Context().get(), request, out); });
}

Result<std::vector<v1::ConnectedGateway>> ComotApi::Gateways(std::string_view platform) {
  v1::ListGatewaysRequest request;
  request.set_platform(std::string(platform));
  request.set_recent_frames(1);
  Result<v1::ListGatewaysResponse> listed = Unary<v1::ListGatewaysResponse>(
      "ListGateways", [&](auto* out) { return gateways_->ListGateways(Context().get(), request, out); });
  if (!listed.ok()) return listed.status();
  return std::vector<v1::ConnectedGateway>(listed->gateways().begin(), listed->gateways().end());
}

}  // namespace comot::reliability
