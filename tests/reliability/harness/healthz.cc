#include "tests/reliability/harness/healthz.h"

#include <string>

#include "server/test_http_client.h"

namespace comot::reliability {

Status GetHealthz(int http_port) {
  server::testing::TestHttpRequest request;
  request.target = "/healthz";
  Result<server::testing::TestHttpResponse> response = server::testing::HttpCall(http_port, request);
  if (!response.ok()) return Status::Internal("GET /healthz: " + response.status().message());
  if (response->status != 200) {
    return Status::Internal("GET /healthz: " + std::to_string(response->status) + " " + response->body);
  }
  return Status::Ok();
}

}  // namespace comot::reliability
