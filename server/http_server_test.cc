// The HTTP/JSON front end on a real civetweb server on loopback, driven by a real HTTP client: a
// tiny route table bound to toy handlers of the gRPC-method form over real comot.v1 messages.
#include "server/http_server.h"

#include <atomic>
#include <functional>

#include <gtest/gtest.h>

#include "comot/v1/library.pb.h"
#include "server/operational_routes.h"
#include "contract/proto_json.h"
#include "server/test_http_client.h"

namespace comot::server {
namespace {

using testing::HttpCall;
using testing::TestHttpRequest;
using testing::TestHttpResponse;

constexpr const char* kToken = "loopback-token";
const std::string kCert = std::string(COMOT_SERVER_TESTDATA) + "/localhost.crt";
const std::string kKey = std::string(COMOT_SERVER_TESTDATA) + "/localhost.key";

v1::Platform Pioneer() {
  v1::Platform platform;
  v1::PlatformDescription* description = platform.mutable_description();
  description->set_name("pioneer3dx");
  description->set_agent_count(8);
  description->set_arena_width(20);
  description->set_arena_height(20);
  description->set_tick_seconds(0.1);
  description->set_length_unit("m");
  description->set_speed_unit("m/s");
  description->mutable_bounds()->mutable_vmax()->set_max(1.2);
  platform.set_active_library_version(3);
  return platform;
}

// Stands in for the service core: the same functions a gRPC service would call.
grpc::Status GetPlatform(const v1::GetPlatformRequest& request, v1::Platform* response) {
  if (request.platform() != "pioneer3dx") {
    return grpc::Status(grpc::StatusCode::NOT_FOUND, "no platform named '" + request.platform() + "'");
  }
  *response = Pioneer();
  return grpc::Status::OK;
}

grpc::Status CreatePlatform(const v1::CreatePlatformRequest& request, v1::Platform* response) {
  if (request.description().name().empty()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "description.name is empty");
  }
  if (request.description().name() == "pioneer3dx") {
    return grpc::Status(grpc::StatusCode::ALREADY_EXISTS, "platform pioneer3dx exists");
  }
  *response->mutable_description() = request.description();
  return grpc::Status::OK;
}

grpc::Status ListBehaviours(const v1::ListBehavioursRequest& request, v1::ListBehavioursResponse* response) {
  for (uint32_t i = 0; i < request.page_size(); ++i) {
    v1::Behaviour* behaviour = response->add_behaviours();
    behaviour->set_id(i + 1);
    behaviour->set_platform(request.platform());
    behaviour->set_label(request.label());
  }
  return grpc::Status::OK;
}

grpc::Status SetActiveVersion(const v1::SetActiveVersionRequest& request, v1::SetActiveVersionResponse* response) {
  response->mutable_active()->set_platform(request.platform());
  response->mutable_active()->set_version(request.version());
  response->mutable_active()->set_active(true);
  return grpc::Status::OK;
}

std::vector<Route> ToyRoutes() {
  return {
      RpcRoute<v1::GetPlatformRequest, v1::Platform>("GET", "/v1/platforms/{platform}", Access::kRead,
                                                     "comot.v1.LibraryService/GetPlatform", GetPlatform),
      RpcRoute<v1::CreatePlatformRequest, v1::Platform>("POST", "/v1/platforms", Access::kMutate,
                                                        "comot.v1.LibraryService/CreatePlatform", CreatePlatform),
      RpcRoute<v1::ListBehavioursRequest, v1::ListBehavioursResponse>(
          "GET", "/v1/platforms/{platform}/behaviours", Access::kRead, "comot.v1.LibraryService/ListBehaviours",
          ListBehaviours),
      RpcRoute<v1::SetActiveVersionRequest, v1::SetActiveVersionResponse>(
          "POST", "/v1/platforms/{platform}/libraries/{version}:activate", Access::kMutate,
          "comot.v1.LibraryService/SetActiveVersion", SetActiveVersion),
  };
}

// One running front end with the toy routes plus /healthz, /readyz and /metrics.
class Frontend {
 public:
  explicit Frontend(bool allow_anonymous_reads, HttpServerOptions options = {})
      : auth_(kToken, allow_anonymous_reads), metrics_("test") {
    std::vector<Route> routes = ToyRoutes();
    for (Route& route : OperationalRoutes(&metrics_, [this] { return ready_.load(); })) {
      routes.push_back(std::move(route));
    }
    Result<HttpRouter> router = HttpRouter::Create(std::move(routes), &auth_, &metrics_);
    EXPECT_TRUE(router.ok()) << router.status().message();
    options.listen = "127.0.0.1:0";
    Result<std::unique_ptr<HttpServer>> server = HttpServer::Start(options, std::move(router).value());
    EXPECT_TRUE(server.ok()) << server.status().message();
    if (server.ok()) server_ = std::move(server).value();
  }

  bool running() const { return server_ != nullptr; }
  int port() const { return server_->port(); }
  void set_ready(bool ready) { ready_ = ready; }

  TestHttpResponse Call(const std::string& method, const std::string& target, const std::string& body = "",
                        const std::string& token = "", const std::string& ca_file = "") {
    TestHttpRequest request{method, target, body, {}, ca_file};
    if (!token.empty()) request.headers.emplace_back("Authorization", "Bearer " + token);
    Result<TestHttpResponse> response = HttpCall(port(), request);
    EXPECT_TRUE(response.ok()) << response.status().message();
    return response.ok() ? std::move(response).value() : TestHttpResponse{};
  }

 private:
  Authenticator auth_;
  ServerMetrics metrics_;
  std::atomic<bool> ready_{false};
  std::unique_ptr<HttpServer> server_;
};

std::string Json(const google::protobuf::Message& message) {
  std::string json;
  EXPECT_TRUE(contract::ToJson(message, &json).ok());
  return json;
}

TEST(HttpServerTest, AnswersWithTheResponseMessageAsJson) {
  Frontend frontend(/*allow_anonymous_reads=*/true);
  ASSERT_TRUE(frontend.running());
  const TestHttpResponse response = frontend.Call("GET", "/v1/platforms/pioneer3dx");
  EXPECT_EQ(response.status, 200);
  EXPECT_EQ(response.headers.at("content-type"), "application/json");
  EXPECT_EQ(response.body, Json(Pioneer()));
  EXPECT_NE(response.body.find(R"("agentCount":8)"), std::string::npos) << response.body;
  EXPECT_NE(response.body.find(R"("activeLibraryVersion":"3")"), std::string::npos) << response.body;
}

TEST(HttpServerTest, HandlerErrorsBecomeStatusAndJsonBody) {
  Frontend frontend(true);
  ASSERT_TRUE(frontend.running());
  TestHttpResponse response = frontend.Call("GET", "/v1/platforms/nope");
  EXPECT_EQ(response.status, 404);
  EXPECT_EQ(response.body, R"({"code":"NOT_FOUND","message":"no platform named 'nope'"})");

  response = frontend.Call("POST", "/v1/platforms", R"({"description": {"name": "pioneer3dx"}})", kToken);
  EXPECT_EQ(response.status, 409);
  EXPECT_NE(response.body.find(R"("code":"ALREADY_EXISTS")"), std::string::npos);

  response = frontend.Call("POST", "/v1/platforms", R"({"description": {}})", kToken);
  EXPECT_EQ(response.status, 400);
  EXPECT_NE(response.body.find("description.name is empty"), std::string::npos);
}

TEST(HttpServerTest, MalformedJsonIs400NamingTheProblem) {
  Frontend frontend(true);
  ASSERT_TRUE(frontend.running());
  TestHttpResponse response = frontend.Call("POST", "/v1/platforms", R"({"description": {"name": )", kToken);
  EXPECT_EQ(response.status, 400);
  EXPECT_NE(response.body.find(R"("code":"INVALID_ARGUMENT")"), std::string::npos) << response.body;
  EXPECT_NE(response.body.find("malformed JSON for comot.v1.CreatePlatformRequest"), std::string::npos)
      << response.body;

  response = frontend.Call("POST", "/v1/platforms", R"({"descripton": {"name": "x"}})", kToken);
  EXPECT_EQ(response.status, 400);
  EXPECT_NE(response.body.find("descripton"), std::string::npos) << response.body;
}

TEST(HttpServerTest, UnknownRouteIs404AndWrongMethodIs405) {
  Frontend frontend(true);
  ASSERT_TRUE(frontend.running());
  TestHttpResponse response = frontend.Call("GET", "/v1/robots");
  EXPECT_EQ(response.status, 404);
  EXPECT_EQ(response.body, R"({"code":"NOT_FOUND","message":"no route for GET /v1/robots"})");

  response = frontend.Call("DELETE", "/v1/platforms/pioneer3dx", "", kToken);
  EXPECT_EQ(response.status, 405);
  EXPECT_EQ(response.headers.at("allow"), "GET");
  EXPECT_NE(response.body.find("DELETE is not allowed"), std::string::npos) << response.body;
}

TEST(HttpServerTest, MutatingRoutesNeedTheToken) {
  Frontend frontend(true);
  ASSERT_TRUE(frontend.running());
  const std::string body = R"({"description": {"name": "spherobolt", "agentCount": 3}})";
  TestHttpResponse response = frontend.Call("POST", "/v1/platforms", body);
  EXPECT_EQ(response.status, 401);
  EXPECT_EQ(response.headers.at("www-authenticate"), "Bearer");
  EXPECT_NE(response.body.find(R"("code":"UNAUTHENTICATED")"), std::string::npos);

  response = frontend.Call("POST", "/v1/platforms", body, "wrong-token");
  EXPECT_EQ(response.status, 401);
  EXPECT_NE(response.body.find("invalid bearer token"), std::string::npos) << response.body;
  EXPECT_EQ(response.body.find("wrong-token"), std::string::npos);

  response = frontend.Call("POST", "/v1/platforms", body, kToken);
  EXPECT_EQ(response.status, 200) << response.body;
  EXPECT_NE(response.body.find(R"("name":"spherobolt")"), std::string::npos) << response.body;
}

TEST(HttpServerTest, ReadsNeedTheTokenUnlessAnonymousReadsAreAllowed) {
  Frontend closed(/*allow_anonymous_reads=*/false);
  ASSERT_TRUE(closed.running());
  EXPECT_EQ(closed.Call("GET", "/v1/platforms/pioneer3dx").status, 401);
  EXPECT_EQ(closed.Call("GET", "/v1/platforms/pioneer3dx", "", kToken).status, 200);
  EXPECT_EQ(closed.Call("GET", "/healthz").status, 200);  // probes never need it

  Frontend open(/*allow_anonymous_reads=*/true);
  ASSERT_TRUE(open.running());
  EXPECT_EQ(open.Call("GET", "/v1/platforms/pioneer3dx").status, 200);
}

TEST(HttpServerTest, QueryAndPathParametersFillRequestFields) {
  Frontend frontend(true);
  ASSERT_TRUE(frontend.running());
  v1::ListBehavioursResponse expected;
  for (int i = 1; i <= 2; ++i) {
    v1::Behaviour* behaviour = expected.add_behaviours();
    behaviour->set_id(i);
    behaviour->set_platform("spherobolt");
    behaviour->set_label(v1::LABEL_RANDOM);
  }
  TestHttpResponse response = frontend.Call("GET", "/v1/platforms/spherobolt/behaviours?label=LABEL_RANDOM&pageSize=2");
  EXPECT_EQ(response.status, 200);
  EXPECT_EQ(response.body, Json(expected));

  response = frontend.Call("GET", "/v1/platforms/spherobolt/behaviours?page_size=many");
  EXPECT_EQ(response.status, 400);
  EXPECT_NE(response.body.find("'many' is not an unsigned 32-bit integer"), std::string::npos) << response.body;
  response = frontend.Call("GET", "/v1/platforms/spherobolt/behaviours?colour=red");
  EXPECT_EQ(response.status, 400);
  EXPECT_NE(response.body.find("'colour' is not a field"), std::string::npos) << response.body;
}

TEST(HttpServerTest, CustomVerbsAndIntegerPathParameters) {
  Frontend frontend(true);
  ASSERT_TRUE(frontend.running());
  TestHttpResponse response = frontend.Call("POST", "/v1/platforms/pioneer3dx/libraries/4:activate", "", kToken);
  EXPECT_EQ(response.status, 200) << response.body;
  EXPECT_NE(response.body.find(R"("version":"4")"), std::string::npos) << response.body;

  response = frontend.Call("POST", "/v1/platforms/pioneer3dx/libraries/four:activate", "", kToken);
  EXPECT_EQ(response.status, 400);
  EXPECT_NE(response.body.find("'four' is not a 64-bit integer"), std::string::npos) << response.body;

  // The path is the resource; a body may repeat it but not contradict it.
  EXPECT_EQ(frontend.Call("POST", "/v1/platforms/pioneer3dx/libraries/4:activate", R"({"version": "4"})", kToken).status,
            200);
  response = frontend.Call("POST", "/v1/platforms/pioneer3dx/libraries/4:activate", R"({"version": "5"})", kToken);
  EXPECT_EQ(response.status, 400);
  EXPECT_NE(response.body.find("field 'version' is '4' in the path"), std::string::npos) << response.body;
}

TEST(HttpServerTest, OversizeBodyIs413) {
  HttpServerOptions options;
  options.max_body_bytes = 1024;
  Frontend frontend(true, options);
  ASSERT_TRUE(frontend.running());
  const std::string body = R"({"description": {"name": ")" + std::string(4096, 'x') + R"("}})";
  const TestHttpResponse response = frontend.Call("POST", "/v1/platforms", body, kToken);
  EXPECT_EQ(response.status, 413);
  EXPECT_NE(response.body.find("limit of 1024 bytes"), std::string::npos) << response.body;
}

TEST(HttpServerTest, HealthReadinessAndMetrics) {
  Frontend frontend(true);
  ASSERT_TRUE(frontend.running());
  EXPECT_EQ(frontend.Call("GET", "/healthz").status, 200);
  TestHttpResponse response = frontend.Call("GET", "/readyz");
  EXPECT_EQ(response.status, 503);
  EXPECT_NE(response.body.find("UNAVAILABLE"), std::string::npos);
  frontend.set_ready(true);
  EXPECT_EQ(frontend.Call("GET", "/readyz").status, 200);

  frontend.Call("GET", "/v1/platforms/pioneer3dx");
  frontend.Call("GET", "/v1/platforms/pioneer3dx");
  frontend.Call("GET", "/v1/platforms/nope");
  frontend.Call("GET", "/v1/nowhere");
  response = frontend.Call("GET", "/metrics");
  EXPECT_EQ(response.status, 200);
  EXPECT_EQ(response.headers.at("content-type"), "text/plain; version=0.0.4; charset=utf-8");
  const std::string& text = response.body;
  EXPECT_NE(text.find(R"(comot_requests_total{code="OK",method="comot.v1.LibraryService/GetPlatform",transport="http"} 2)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find(R"(comot_requests_total{code="NOT_FOUND",method="comot.v1.LibraryService/GetPlatform",transport="http"} 1)"),
            std::string::npos);
  EXPECT_NE(text.find(R"(comot_requests_total{code="NOT_FOUND",method="unmatched",transport="http"} 1)"),
            std::string::npos);
  EXPECT_NE(text.find(R"(comot_request_duration_seconds_count{method="comot.v1.LibraryService/GetPlatform",transport="http"} 3)"),
            std::string::npos);
  EXPECT_NE(text.find(R"(comot_build_info{version="test"} 1)"), std::string::npos);
  EXPECT_NE(text.find(R"(comot_telemetry_windows_total{result="rejected"} 0)"), std::string::npos);
}

TEST(HttpServerTest, ServesHttpsWithTheGivenCertificate) {
  HttpServerOptions options;
  options.tls_cert_file = kCert;
  options.tls_key_file = kKey;
  Frontend frontend(true, options);
  ASSERT_TRUE(frontend.running());
  const TestHttpResponse response = frontend.Call("GET", "/v1/platforms/pioneer3dx", "", "", kCert);
  EXPECT_EQ(response.status, 200);
  EXPECT_EQ(response.body, Json(Pioneer()));
  // Plain HTTP to the TLS port gets no HTTP answer.
  const Result<TestHttpResponse> plain = HttpCall(frontend.port(), TestHttpRequest{"GET", "/healthz", "", {}, ""});
  EXPECT_TRUE(!plain.ok() || plain->status != 200);
}

TEST(HttpServerTest, StartFailsClearly) {
  const Authenticator auth(kToken, true);
  ServerMetrics metrics("test");
  auto router = [&] { return std::move(HttpRouter::Create(ToyRoutes(), &auth, &metrics)).value(); };

  HttpServerOptions options;
  options.listen = "127.0.0.1:0";
  options.tls_cert_file = kCert;
  options.tls_key_file = "/nonexistent/server.key";
  Result<std::unique_ptr<HttpServer>> server = HttpServer::Start(options, router());
  ASSERT_FALSE(server.ok());
  EXPECT_NE(server.status().message().find("/nonexistent/server.key"), std::string::npos) << server.status().message();

  options.tls_key_file = "";
  server = HttpServer::Start(options, router());
  ASSERT_FALSE(server.ok());
  EXPECT_NE(server.status().message().find("both a certificate and a key"), std::string::npos);

  options.tls_cert_file = "";
  options.listen = "256.1.1.1:80";
  server = HttpServer::Start(options, router());
  ASSERT_FALSE(server.ok());
  EXPECT_NE(server.status().message().find("256.1.1.1:80"), std::string::npos) << server.status().message();
}

TEST(HttpRouterTest, RejectsMalformedRouteTables) {
  const Authenticator auth(kToken, true);
  ServerMetrics metrics("test");
  auto create = [&](std::vector<Route> routes) { return HttpRouter::Create(std::move(routes), &auth, &metrics); };

  Result<HttpRouter> router = create({RpcRoute<v1::GetPlatformRequest, v1::Platform>(
      "GET", "/v1/platforms/{name}", Access::kRead, "x", GetPlatform)});
  ASSERT_FALSE(router.ok());
  EXPECT_NE(router.status().message().find("{name} is not a singular scalar field of comot.v1.GetPlatformRequest"),
            std::string::npos)
      << router.status().message();

  std::vector<Route> twice = ToyRoutes();
  twice.push_back(ToyRoutes().front());
  EXPECT_FALSE(create(std::move(twice)).ok());

  for (const char* pattern : {"v1/x", "/v1//x", "/v1/{a", "/v1/{a}b", "/v1/{A}"}) {
    Route route{"GET", pattern, Access::kRead, "x", [](const RouteRequest&) { return HttpResponse{}; }};
    EXPECT_FALSE(create({route}).ok()) << pattern;
  }
  Route route{"FETCH", "/v1/x", Access::kRead, "x", [](const RouteRequest&) { return HttpResponse{}; }};
  EXPECT_FALSE(create({route}).ok());
}

}  // namespace
}  // namespace comot::server
