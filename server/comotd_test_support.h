// What the comotd integration tests share: a real Comotd in-process on loopback ports over a real
// SQLite file in a temporary directory, restartable like a server; real gRPC stubs and the HTTP test
// client, both carrying the token; and telemetry recorded from the simulated Sphero swarm.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "comot/v1/gateway.grpc.pb.h"
#include "comot/v1/jobs.grpc.pb.h"
#include "comot/v1/library.grpc.pb.h"
#include "comot/v1/telemetry.grpc.pb.h"
#include "comot/v1/tuning.grpc.pb.h"
#include "robot_gateways/sphero/sphero_swarm.h"
#include "server/comotd.h"
#include "contract/proto_json.h"
#include "contract/status_codes.h"
#include "server/test_http_client.h"
#include "server/types_conversion.h"
#include "storage/store_test_support.h"

namespace comot::server::testing {

inline constexpr std::string_view kToken = "integration-test-token";
inline constexpr std::string_view kSphero = "spherobolt";
inline constexpr int kRecordingTicks = 40;  // 10 s of Sphero time per window

inline std::vector<TrajectoryFrame> RecordSphero(const SwarmParams& params, int ticks, std::uint64_t seed) {
  SpheroSwarm swarm;
  swarm.Reset(seed);
  return swarm.Run(params, ticks).frames;
}

inline void AddFrames(const std::vector<TrajectoryFrame>& frames, google::protobuf::RepeatedPtrField<v1::Frame>* out) {
  for (const TrajectoryFrame& frame : frames) ToProto(frame, out->Add());
}

inline std::string Json(const google::protobuf::Message& message) {
  std::string json;
  EXPECT_TRUE(contract::ToJson(message, &json).ok());
  return json;
}

// The HTTP answer equals the gRPC one: the same JSON for a success, the same code and message for
// an error.
inline void ExpectSameAnswer(const grpc::Status& status, const google::protobuf::Message& grpc_response,
                             const TestHttpResponse& http) {
  if (status.ok()) {
    ASSERT_EQ(http.status, 200) << http.body;
    EXPECT_EQ(http.body, Json(grpc_response));
    return;
  }
  EXPECT_EQ(http.status, contract::HttpStatusFor(status.error_code())) << http.body;
  const nlohmann::json error = nlohmann::json::parse(http.body);
  EXPECT_EQ(error.value("code", ""), contract::StatusCodeName(status.error_code()));
  EXPECT_EQ(error.value("message", ""), status.error_message());
}

// A call's context: the token (none when empty) and a deadline.
inline std::unique_ptr<grpc::ClientContext> Context(std::string_view token = kToken,
                                                    std::chrono::seconds deadline = std::chrono::seconds(20)) {
  auto context = std::make_unique<grpc::ClientContext>();
  context->set_deadline(std::chrono::system_clock::now() + deadline);
  if (!token.empty()) context->AddMetadata("authorization", "Bearer " + std::string(token));
  return context;
}

class ComotdTest : public ::testing::Test {
 protected:
  void SetUp() override {
    token_file_ = dir_.path() / "token";
    std::ofstream(token_file_) << kToken << "\n";
    std::filesystem::permissions(token_file_, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
    StartServer();
  }

  ServerOptions Options() const {
    ServerOptions options;
    options.grpc_listen = "127.0.0.1:0";
    options.http_listen = "127.0.0.1:0";
    options.db_path = (dir_.path() / "var" / "comot.db").string();
    options.token_file = token_file_.string();
    if (adjust_options_) adjust_options_(&options);
    return options;
  }

  // Set in a fixture's constructor to start the server with other options.
  std::function<void(ServerOptions*)> adjust_options_;

  void StartServer(GatewayHubOptions gateways = {}) {
    Result<std::unique_ptr<Comotd>> server = Comotd::Start(Options(), gateways);
    ASSERT_TRUE(server.ok()) << server.status().message();
    server_ = std::move(*server);
    channel_ = grpc::CreateChannel(server_->grpc_address(), grpc::InsecureChannelCredentials());
    library_ = v1::LibraryService::NewStub(channel_);
    telemetry_ = v1::TelemetryService::NewStub(channel_);
    tuning_ = v1::TuningService::NewStub(channel_);
    jobs_ = v1::JobService::NewStub(channel_);
    gateway_ = v1::GatewayService::NewStub(channel_);
  }

  // Stops the server as SIGTERM would, closes the database, and starts again on the same file.
  void RestartServer() {
    server_->Shutdown(std::chrono::seconds(5));
    server_.reset();
    StartServer();
  }

  TestHttpResponse Http(std::string method, std::string target, std::string body = "",
                        std::string_view token = kToken) const {
    TestHttpRequest request;
    request.method = std::move(method);
    request.target = std::move(target);
    request.body = std::move(body);
    if (!token.empty()) request.headers.emplace_back("Authorization", "Bearer " + std::string(token));
    Result<TestHttpResponse> response = HttpCall(server_->http_port(), request);
    EXPECT_TRUE(response.ok()) << response.status().message();
    return response.ok() ? *response : TestHttpResponse{};
  }

  std::vector<v1::Behaviour> Behaviours(std::string_view platform = kSphero) {
    v1::ListBehavioursRequest request;
    request.set_platform(std::string(platform));
    request.set_page_size(1000);
    v1::ListBehavioursResponse response;
    const grpc::Status status = library_->ListBehaviours(Context().get(), request, &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return {response.behaviours().begin(), response.behaviours().end()};
  }

  v1::Behaviour Behaviour(std::string_view name) {
    for (const v1::Behaviour& b : Behaviours()) {
      if (b.name() == name) return b;
    }
    ADD_FAILURE() << "no behaviour " << name;
    return {};
  }

  // A recorded window of stored behaviour `behaviour`.
  static v1::TelemetryWindow Window(const v1::Behaviour& behaviour, std::string gateway_id, std::uint64_t sequence,
                                    int ticks = kRecordingTicks) {
    v1::TelemetryWindow window;
    window.set_gateway_id(std::move(gateway_id));
    window.set_sequence(sequence);
    window.set_platform(behaviour.platform());
    window.set_behaviour_id(behaviour.id());
    Result<SwarmParams> params = ParamsFromProto(behaviour.params(), "params");
    EXPECT_TRUE(params.ok());
    AddFrames(RecordSphero(*params, ticks, sequence), window.mutable_frames());
    return window;
  }

  // One window of every Sphero preset (labelled `only`, or all), in one Upload stream.
  v1::UploadSummary UploadPresetWindows(std::optional<v1::Label> only = std::nullopt,
                                        std::string gateway_id = "recorder") {
    std::vector<v1::TelemetryWindow> windows;
    for (const v1::Behaviour& b : Behaviours()) {
      if (b.origin() != v1::BEHAVIOUR_ORIGIN_PRESET || (only && b.label() != *only)) continue;
      windows.push_back(Window(b, gateway_id, windows.size() + 1));
    }
    return Upload(windows);
  }

  v1::UploadSummary Upload(const std::vector<v1::TelemetryWindow>& windows, std::string_view token = kToken,
                           grpc::Status* status_out = nullptr) {
    v1::UploadSummary summary;
    auto context = Context(token);
    std::unique_ptr<grpc::ClientWriter<v1::TelemetryWindow>> writer = telemetry_->Upload(context.get(), &summary);
    for (const v1::TelemetryWindow& window : windows) {
      if (!writer->Write(window)) break;
    }
    writer->WritesDone();
    const grpc::Status status = writer->Finish();
    if (status_out != nullptr) {
      *status_out = status;
    } else {
      EXPECT_TRUE(status.ok()) << status.error_message();
    }
    return summary;
  }

  v1::LibraryVersion Rebuild(bool activate = true) {
    v1::RebuildLibraryRequest request;
    request.set_platform(std::string(kSphero));
    request.set_activate(activate);
    v1::LibraryVersion version;
    const grpc::Status status = library_->RebuildLibrary(Context().get(), request, &version);
    EXPECT_TRUE(status.ok()) << status.error_message();
    return version;
  }

  TestTempDir dir_;
  std::filesystem::path token_file_;
  std::unique_ptr<Comotd> server_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::LibraryService::Stub> library_;
  std::unique_ptr<v1::TelemetryService::Stub> telemetry_;
  std::unique_ptr<v1::TuningService::Stub> tuning_;
  std::unique_ptr<v1::JobService::Stub> jobs_;
  std::unique_ptr<v1::GatewayService::Stub> gateway_;
};

}  // namespace comot::server::testing
