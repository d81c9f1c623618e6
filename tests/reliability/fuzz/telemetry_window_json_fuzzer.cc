// libFuzzer target: a telemetry window as an HTTP client sends it, POST
// /v1/platforms/{platform}/windows with the window in the protobuf JSON mapping, through comotd's
// HTTP router — route matching, the token, the query string, the body parsed into
// comot.v1.TelemetryWindow, path and query parameters set into it — and the route's handler as far
// as the server goes before storing (window_pipeline.h), then the answer printed as JSON.
//
// Input: the request target (path, then '?' and the query string, as civetweb passes them) on the
// first line, the body after it. Any 2xx or 4xx answer is legitimate; a 5xx for what a client sent
// is a finding, like a crash, a sanitizer report, a leak or a hang.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "server/api_methods.h"
#include "server/grpc_status.h"
#include "server/http_router.h"
#include "tests/reliability/fuzz/fuzz_check.h"
#include "tests/reliability/fuzz/window_pipeline.h"

namespace {

constexpr std::string_view kToken = "fuzz-token";

// The server's route for UploadWindow (server/http_routes.cc), its handler cut off before the store.
const comot::server::HttpRouter& Router() {
  using namespace comot::server;
  static Authenticator auth{std::string(kToken), false};
  static ServerMetrics metrics("fuzz");
  static const HttpRouter router = [] {
    comot::Result<HttpRouter> created = HttpRouter::Create(
        {RpcRoute<comot::v1::TelemetryWindow, comot::v1::WindowAck>(
            "POST", "/v1/platforms/{platform}/windows", api::kUploadWindow.access, std::string(api::kUploadWindow.name),
            [](const comot::v1::TelemetryWindow& window, comot::v1::WindowAck* ack) {
              return ToGrpcStatus(comot::fuzz::AcknowledgeAsServer(window, ack));
            })},
        &auth, &metrics);
    if (!created.ok()) comot::fuzz::Fail("the route table is refused: " + created.status().message());
    return *std::move(created);
  }();
  return router;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const std::string_view target = input.substr(0, input.find('\n'));
  comot::server::HttpRequest request;
  request.method = "POST";
  request.path = std::string(target.substr(0, target.find('?')));
  if (target.find('?') != std::string_view::npos) request.query = std::string(target.substr(target.find('?') + 1));
  request.authorization = "Bearer " + std::string(kToken);
  if (target.size() < input.size()) request.body = std::string(input.substr(target.size() + 1));
  const comot::server::HttpResponse response = Router().Handle(request);
  if (response.status >= 500) {
    comot::fuzz::Fail("HTTP " + std::to_string(response.status) + " for a client's request: " + response.body);
  }
  return 0;
}
