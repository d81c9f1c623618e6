// comotd's gRPC API as the reliability suite's clients call it: each ComotApi on a TCP connection of
// its own (as separate gateways and tools would be, rather than multiplexed on one), every call with
// the token and a deadline, and every failure a Status naming the call, gRPC's code and message.
#pragma once

#include <grpcpp/grpcpp.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "comot/v1/gateway.grpc.pb.h"
#include "comot/v1/jobs.grpc.pb.h"
#include "comot/v1/library.grpc.pb.h"
#include "comot/v1/telemetry.grpc.pb.h"
#include "comot/v1/tuning.grpc.pb.h"
#include "engine/common/status.h"

namespace comot::reliability {

inline constexpr std::string_view kSphero = "spherobolt";

// A channel that shares no connection with any other channel of this process, and reconnects
// within a second of the server's return.
std::shared_ptr<grpc::Channel> OwnChannel(const std::string& address);

// A call's context: the token (none when empty) and a deadline.
std::unique_ptr<grpc::ClientContext> CallContext(std::string_view token, std::chrono::milliseconds deadline);

// "Tune: UNAVAILABLE: failed to connect"; OK for an OK status.
Status FromGrpc(std::string_view call, const grpc::Status& status);

class ComotApi {
 public:
  ComotApi(const std::string& address, std::string token);

  Result<v1::Platform> GetPlatform(std::string_view platform);
  Result<std::vector<v1::Behaviour>> Behaviours(std::string_view platform);
  // GetSender: the highest sequence stored from `gateway_id`, 0 for none.
  Result<std::uint64_t> LastSequence(const std::string& gateway_id);
  // One Upload stream of `windows`, half-closed at once.
  Result<v1::UploadSummary> Upload(const std::vector<v1::TelemetryWindow>& windows);
  // RebuildLibrary, activating the new version.
  Result<v1::LibraryVersion> Rebuild(std::string_view platform);
  // GetLibraryVersion of the active version, with its library document.
  Result<v1::LibraryVersion> ActiveLibrary(std::string_view platform);
  Result<v1::TuneResponse> Tune(const v1::TuneRequest& request);
  Result<v1::Job> Grow(const v1::GrowLibraryRequest& request);
  Result<v1::Job> GetJob(const std::string& job_id);
  Result<std::vector<v1::ConnectedGateway>> Gateways(std::string_view platform);

 private:
  std::unique_ptr<grpc::ClientContext> Context() const { return CallContext(token_, std::chrono::seconds(20)); }

  std::string token_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::LibraryService::Stub> library_;
  std::unique_ptr<v1::TelemetryService::Stub> telemetry_;
  std::unique_ptr<v1::TuningService::Stub> tuning_;
  std::unique_ptr<v1::JobService::Stub> jobs_;
  std::unique_ptr<v1::GatewayService::Stub> gateways_;
};

}  // namespace comot::reliability
