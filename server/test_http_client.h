// A minimal blocking HTTP/1.1 client for the loopback tests: one request per connection
// ("Connection: close"), plain or TLS, to 127.0.0.1. Deliberately independent of civetweb, so the
// tests exercise the server from the outside.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "engine/common/status.h"

namespace comot::server::testing {

struct TestHttpResponse {
  int status = 0;
  std::map<std::string, std::string> headers;  // names in lower case
  std::string body;
};

struct TestHttpRequest {
  std::string method = "GET";
  std::string target = "/";  // path and query
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;
  // PEM file of the CA to trust; non-empty: TLS, verifying the server as "localhost".
  std::string tls_ca_file;
};

Result<TestHttpResponse> HttpCall(int port, const TestHttpRequest& request);

}  // namespace comot::server::testing
