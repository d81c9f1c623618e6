// The gRPC front end on loopback with real clients: health, reflection, auth, metrics, TLS,
// graceful shutdown, and an HTTP route answering exactly like its gRPC twin.
#include "server/grpc_server.h"

#include <algorithm>
#include <chrono>
#include <fstream>
#include <thread>

#include <google/protobuf/unknown_field_set.h>
#include <gtest/gtest.h>

#include "comot/v1/jobs.grpc.pb.h"
#include "comot/v1/library.grpc.pb.h"
#include "server/auth.h"
#include "server/http_server.h"
#include "contract/proto_json.h"
#include "server/test_grpc_client.h"
#include "server/test_http_client.h"

namespace comot::server {
namespace {

constexpr const char* kToken = "grpc-token";
const std::string kCert = std::string(COMOT_SERVER_TESTDATA) + "/localhost.crt";
const std::string kKey = std::string(COMOT_SERVER_TESTDATA) + "/localhost.key";

// The shared "core" both front ends call.
grpc::Status GetPlatform(const v1::GetPlatformRequest& request, v1::Platform* response) {
  if (request.platform() != "spherobolt") {
    return grpc::Status(grpc::StatusCode::NOT_FOUND, "no platform named '" + request.platform() + "'");
  }
  response->mutable_description()->set_name("spherobolt");
  response->mutable_description()->set_agent_count(3);
  response->mutable_behaviours()->set_collective(6);
  return grpc::Status::OK;
}

class ToyLibraryService final : public v1::LibraryService::Service {
 public:
  explicit ToyLibraryService(const Authenticator* auth) : auth_(auth) {}

  grpc::Status GetPlatform(grpc::ServerContext* context, const v1::GetPlatformRequest* request,
                           v1::Platform* response) override {
    if (grpc::Status auth = auth_->Check(Access::kRead, *context); !auth.ok()) return auth;
    return server::GetPlatform(*request, response);
  }

  grpc::Status CreatePlatform(grpc::ServerContext* context, const v1::CreatePlatformRequest* request,
                              v1::Platform* response) override {
    if (grpc::Status auth = auth_->Check(Access::kMutate, *context); !auth.ok()) return auth;
    *response->mutable_description() = request->description();
    return grpc::Status::OK;
  }

 private:
  const Authenticator* auth_;
};

// WatchJob that never finishes on its own: a stream for the shutdown test to drain.
class EndlessJobService final : public v1::JobService::Service {
 public:
  grpc::Status WatchJob(grpc::ServerContext* context, const v1::WatchJobRequest* request,
                        grpc::ServerWriter<v1::Job>* writer) override {
    v1::Job job;
    job.set_id(request->job_id());
    job.set_state(v1::Job::RUNNING);
    writer->Write(job);
    while (!context->IsCancelled()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return grpc::Status::CANCELLED;
  }
};

class GrpcServerTest : public ::testing::Test {
 protected:
  void Start(GrpcServerOptions options = {}) {
    options.listen = "127.0.0.1:0";
    Result<std::unique_ptr<GrpcServer>> server = GrpcServer::Start(options, {&library_, &jobs_}, &metrics_);
    ASSERT_TRUE(server.ok()) << server.status().message();
    server_ = std::move(server).value();
    channel_ = grpc::CreateChannel("127.0.0.1:" + std::to_string(server_->port()), grpc::InsecureChannelCredentials());
  }

  static std::unique_ptr<grpc::ClientContext> Context(const std::string& token = "") {
    auto context = std::make_unique<grpc::ClientContext>();
    context->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(5));
    if (!token.empty()) context->AddMetadata("authorization", "Bearer " + token);
    return context;
  }

  // grpc.health.v1.Health/Check for the whole server: 1 SERVING, 2 NOT_SERVING.
  uint64_t HealthStatus() {
    std::string response;
    const grpc::Status status = testing::GenericCall(channel_, "/grpc.health.v1.Health/Check", "", &response);
    EXPECT_TRUE(status.ok()) << status.error_message();
    google::protobuf::UnknownFieldSet fields;
    EXPECT_TRUE(fields.ParseFromString(response));
    return fields.field_count() == 1 && fields.field(0).number() == 1 ? fields.field(0).varint() : 0;
  }

  Authenticator auth_{kToken, /*allow_anonymous_reads=*/false};
  ServerMetrics metrics_{"test"};
  ToyLibraryService library_{&auth_};
  EndlessJobService jobs_;
  std::unique_ptr<GrpcServer> server_;
  std::shared_ptr<grpc::Channel> channel_;
};

TEST_F(GrpcServerTest, HealthServiceReportsServing) {
  Start();
  EXPECT_EQ(HealthStatus(), 1u);
  server_->SetServing(false);
  EXPECT_EQ(HealthStatus(), 2u);
}

TEST_F(GrpcServerTest, ReflectionListsTheServices) {
  Start();
  // ServerReflectionRequest{list_services: ""}: field 7, length-delimited, empty.
  const std::string request("\x3a\x00", 2);
  std::string response;
  const grpc::Status status = testing::GenericCall(
      channel_, "/grpc.reflection.v1alpha.ServerReflection/ServerReflectionInfo", request, &response);
  ASSERT_TRUE(status.ok()) << status.error_message();
  // ServerReflectionResponse.list_services_response (6) → repeated ServiceResponse (1) → name (1).
  std::vector<std::string> names;
  google::protobuf::UnknownFieldSet top;
  ASSERT_TRUE(top.ParseFromString(response));
  for (int i = 0; i < top.field_count(); ++i) {
    if (top.field(i).number() != 6) continue;
    google::protobuf::UnknownFieldSet list;
    ASSERT_TRUE(list.ParseFromString(top.field(i).length_delimited()));
    for (int j = 0; j < list.field_count(); ++j) {
      google::protobuf::UnknownFieldSet service;
      ASSERT_TRUE(service.ParseFromString(list.field(j).length_delimited()));
      names.push_back(service.field(0).length_delimited());
    }
  }
  EXPECT_NE(std::find(names.begin(), names.end(), "comot.v1.LibraryService"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "comot.v1.JobService"), names.end());
  EXPECT_NE(std::find(names.begin(), names.end(), "grpc.reflection.v1alpha.ServerReflection"), names.end());
}

TEST_F(GrpcServerTest, CallsWithoutTheRightTokenAreUnauthenticated) {
  Start();
  auto stub = v1::LibraryService::NewStub(channel_);
  v1::CreatePlatformRequest request;
  request.mutable_description()->set_name("new");
  v1::Platform response;

  grpc::Status status = stub->CreatePlatform(Context().get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_NE(status.error_message().find("authorization: Bearer <token>"), std::string::npos);
  status = stub->CreatePlatform(Context("guess").get(), request, &response);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(status.error_message(), "invalid bearer token");
  status = stub->CreatePlatform(Context(kToken).get(), request, &response);
  EXPECT_TRUE(status.ok()) << status.error_message();
  EXPECT_EQ(response.description().name(), "new");

  v1::GetPlatformRequest get;
  get.set_platform("spherobolt");
  EXPECT_EQ(stub->GetPlatform(Context().get(), get, &response).error_code(), grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_TRUE(stub->GetPlatform(Context(kToken).get(), get, &response).ok());
}

TEST_F(GrpcServerTest, InterceptorCountsEveryCall) {
  Start();
  auto stub = v1::LibraryService::NewStub(channel_);
  v1::GetPlatformRequest request;
  v1::Platform response;
  request.set_platform("spherobolt");
  ASSERT_TRUE(stub->GetPlatform(Context(kToken).get(), request, &response).ok());
  request.set_platform("unknown");
  EXPECT_EQ(stub->GetPlatform(Context(kToken).get(), request, &response).error_code(), grpc::StatusCode::NOT_FOUND);
  EXPECT_EQ(stub->GetPlatform(Context().get(), request, &response).error_code(), grpc::StatusCode::UNAUTHENTICATED);

  const std::string text = metrics_.Serialize();
  for (const char* code : {"OK", "NOT_FOUND", "UNAUTHENTICATED"}) {
    const std::string series = std::string(R"(comot_requests_total{code=")") + code +
                               R"(",method="comot.v1.LibraryService/GetPlatform",transport="grpc"} 1)";
    EXPECT_NE(text.find(series), std::string::npos) << series << "\n" << text;
  }
  EXPECT_NE(text.find(R"(comot_request_duration_seconds_count{method="comot.v1.LibraryService/GetPlatform",transport="grpc"} 3)"),
            std::string::npos);
}

TEST_F(GrpcServerTest, ServesTlsWithTheGivenCertificate) {
  GrpcServerOptions options;
  options.tls_cert_file = kCert;
  options.tls_key_file = kKey;
  Start(options);
  grpc::SslCredentialsOptions ssl;
  std::ifstream in(kCert);
  ssl.pem_root_certs.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  auto secure = grpc::CreateChannel("localhost:" + std::to_string(server_->port()), grpc::SslCredentials(ssl));
  auto stub = v1::LibraryService::NewStub(secure);
  v1::GetPlatformRequest request;
  request.set_platform("spherobolt");
  v1::Platform response;
  const grpc::Status status = stub->GetPlatform(Context(kToken).get(), request, &response);
  EXPECT_TRUE(status.ok()) << status.error_message();

  auto plain = v1::LibraryService::NewStub(channel_);
  auto context = Context(kToken);
  context->set_deadline(std::chrono::system_clock::now() + std::chrono::milliseconds(500));
  EXPECT_FALSE(plain->GetPlatform(context.get(), request, &response).ok());
}

// Both front ends share the process's OpenSSL; stopping the HTTPS one must not break gRPC's TLS.
TEST_F(GrpcServerTest, BothFrontEndsServeTlsInOneProcess) {
  GrpcServerOptions options;
  options.tls_cert_file = kCert;
  options.tls_key_file = kKey;
  Start(options);
  grpc::SslCredentialsOptions ssl;
  std::ifstream in(kCert);
  ssl.pem_root_certs.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  auto secure_stub = [&] {  // each on a connection (and TLS handshake) of its own
    grpc::ChannelArguments arguments;
    arguments.SetInt(GRPC_ARG_USE_LOCAL_SUBCHANNEL_POOL, 1);
    return v1::LibraryService::NewStub(grpc::CreateCustomChannel(
        "localhost:" + std::to_string(server_->port()), grpc::SslCredentials(ssl), arguments));
  };
  v1::GetPlatformRequest request;
  request.set_platform("spherobolt");
  v1::Platform response;

  Authenticator open_reads(kToken, true);
  Result<HttpRouter> router = HttpRouter::Create(
      {RpcRoute<v1::GetPlatformRequest, v1::Platform>("GET", "/v1/platforms/{platform}", Access::kRead,
                                                     "comot.v1.LibraryService/GetPlatform", GetPlatform)},
      &open_reads, &metrics_);
  ASSERT_TRUE(router.ok());
  HttpServerOptions http_options;
  http_options.listen = "127.0.0.1:0";
  http_options.tls_cert_file = kCert;
  http_options.tls_key_file = kKey;
  Result<std::unique_ptr<HttpServer>> https = HttpServer::Start(http_options, std::move(router).value());
  ASSERT_TRUE(https.ok()) << https.status().message();
  const Result<testing::TestHttpResponse> answer =
      testing::HttpCall((*https)->port(), {"GET", "/v1/platforms/spherobolt", "", {}, kCert});
  ASSERT_TRUE(answer.ok()) << answer.status().message();
  EXPECT_EQ(answer->status, 200);
  EXPECT_TRUE(secure_stub()->GetPlatform(Context(kToken).get(), request, &response).ok());

  (*https)->Stop();  // a new TLS connection afterwards still works
  const grpc::Status status = secure_stub()->GetPlatform(Context(kToken).get(), request, &response);
  EXPECT_TRUE(status.ok()) << status.error_message();
}

TEST_F(GrpcServerTest, ShutdownDrainsThenCancelsOpenStreams) {
  Start();
  auto stub = v1::JobService::NewStub(channel_);
  auto context = Context(kToken);
  v1::WatchJobRequest request;
  request.set_job_id("job-1");
  std::unique_ptr<grpc::ClientReader<v1::Job>> reader = stub->WatchJob(context.get(), request);
  v1::Job job;
  ASSERT_TRUE(reader->Read(&job));
  EXPECT_EQ(job.state(), v1::Job::RUNNING);

  const auto start = std::chrono::steady_clock::now();
  server_->Shutdown(std::chrono::milliseconds(200));
  const auto took = std::chrono::steady_clock::now() - start;
  EXPECT_GE(took, std::chrono::milliseconds(150));
  EXPECT_LT(took, std::chrono::seconds(3));
  EXPECT_FALSE(reader->Read(&job));
  EXPECT_FALSE(reader->Finish().ok());
}

TEST_F(GrpcServerTest, StartFailsClearly) {
  Start();
  GrpcServerOptions options;
  options.listen = "127.0.0.1:" + std::to_string(server_->port());
  Result<std::unique_ptr<GrpcServer>> second = GrpcServer::Start(options, {}, &metrics_);
  ASSERT_FALSE(second.ok());
  EXPECT_NE(second.status().message().find(options.listen), std::string::npos) << second.status().message();

  options.listen = "127.0.0.1:0";
  options.tls_cert_file = kCert;
  options.tls_key_file = "/nonexistent/server.key";
  second = GrpcServer::Start(options, {}, &metrics_);
  ASSERT_FALSE(second.ok());
  EXPECT_NE(second.status().message().find("/nonexistent/server.key"), std::string::npos);

  // A key file that is not a key, or a certificate as its own key: the reason, not "address in use"
  // (gRPC's BuildAndStart fails alike for both).
  for (const std::string& not_the_key : {kCert, std::string(COMOT_SERVER_TESTDATA) + "/README.md"}) {
    options.tls_key_file = not_the_key;
    second = GrpcServer::Start(options, {}, &metrics_);
    ASSERT_FALSE(second.ok());
    EXPECT_EQ(second.status().code(), Status::Code::kInvalidArgument);
    EXPECT_NE(second.status().message().find("TLS key " + not_the_key), std::string::npos)
        << second.status().message();
    EXPECT_EQ(second.status().message().find("address in use"), std::string::npos) << second.status().message();
  }
}

TEST_F(GrpcServerTest, HttpTwinAnswersWithTheSameJson) {
  Start();
  Authenticator open_reads(kToken, true);
  Result<HttpRouter> router = HttpRouter::Create(
      {RpcRoute<v1::GetPlatformRequest, v1::Platform>("GET", "/v1/platforms/{platform}", Access::kRead,
                                                     "comot.v1.LibraryService/GetPlatform", GetPlatform)},
      &open_reads, &metrics_);
  ASSERT_TRUE(router.ok());
  HttpServerOptions http_options;
  http_options.listen = "127.0.0.1:0";
  Result<std::unique_ptr<HttpServer>> http = HttpServer::Start(http_options, std::move(router).value());
  ASSERT_TRUE(http.ok()) << http.status().message();

  auto stub = v1::LibraryService::NewStub(channel_);
  for (const char* name : {"spherobolt", "unknown"}) {
    v1::GetPlatformRequest request;
    request.set_platform(name);
    v1::Platform response;
    const grpc::Status status = stub->GetPlatform(Context(kToken).get(), request, &response);
    const Result<testing::TestHttpResponse> twin =
        testing::HttpCall((*http)->port(), {"GET", std::string("/v1/platforms/") + name, "", {}, ""});
    ASSERT_TRUE(twin.ok());
    if (status.ok()) {
      std::string json;
      ASSERT_TRUE(contract::ToJson(response, &json).ok());
      EXPECT_EQ(twin->status, 200);
      EXPECT_EQ(twin->body, json);
    } else {
      EXPECT_EQ(twin->status, 404);
      EXPECT_NE(twin->body.find(status.error_message()), std::string::npos) << twin->body;
    }
  }
  EXPECT_NE(metrics_.Serialize().find(R"(code="NOT_FOUND",method="comot.v1.LibraryService/GetPlatform",transport="http")"),
            std::string::npos);
}

}  // namespace
}  // namespace comot::server
