// The HTTP/JSON front end's routing, independent of the web server underneath: a table of routes,
// each {HTTP method, path pattern, access, name, handler}, and the dispatch of one request through
// it — matching (404, 405), authentication (401), the body limit (413), the handler, and metrics.
//
// Path patterns are literal segments and parameters: "/v1/platforms/{platform}/libraries/{version}",
// with an optional literal suffix after a parameter for custom verbs: "/v1/jobs/{job_id}:cancel".
// A parameter matches one non-empty segment without '/' or ':'. The first route in table order
// whose pattern and method match wins; a path that matches only under other methods is 405.
//
// RpcRoute binds a route to a function of the form a gRPC method body has,
// `grpc::Status(const Req&, Resp*)`, over the same comot.v1 messages: the request is the JSON body
// (protobuf JSON mapping), then query parameters, then path parameters, each filling fields by
// name; the response is Resp as JSON, or an error body {"code": "NOT_FOUND", "message": "…"} with
// the HTTP status of the code. So the two front ends cannot disagree about a request or an answer.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <grpcpp/support/status.h>

#include "engine/common/status.h"
#include "server/auth.h"
#include "server/metrics.h"

namespace comot::server {

struct HttpRequest {
  std::string method;         // "GET", "POST", …
  std::string path;           // URL-decoded, without the query string
  std::string query;          // still percent-encoded, without the '?'
  std::string authorization;  // the Authorization header; "" when absent
  std::string peer;           // the client's address, "127.0.0.1:53120", for the log; "" when unknown
  std::string body;
  // When non-zero, the body was longer than this limit (in bytes) and was not read; the router
  // answers 413.
  size_t body_limit_exceeded = 0;
};

struct HttpResponse {
  int status = 200;
  std::string content_type = "application/json";
  std::string body;
  std::vector<std::pair<std::string, std::string>> headers;  // beyond Content-Type and -Length
  // The gRPC code the answer corresponds to: the `code` label in comot_requests_total.
  grpc::StatusCode code = grpc::StatusCode::OK;
};

// What a handler sees of a request.
struct RouteRequest {
  const HttpRequest& http;
  std::vector<std::pair<std::string, std::string>> path_params;   // decoded, in pattern order
  std::vector<std::pair<std::string, std::string>> query_params;  // decoded, in request order
};

using RouteHandler = std::function<HttpResponse(const RouteRequest&)>;

struct Route {
  std::string method;   // "GET", "POST", "PUT", "PATCH" or "DELETE"
  std::string pattern;  // see above
  Access access = Access::kRead;
  // The `method` label in metrics: for RPC routes, the gRPC method they mirror
  // ("comot.v1.LibraryService/GetPlatform").
  std::string name;
  RouteHandler handler;
  // Set by RpcRoute: the router checks at start-up that every path parameter names a field of it.
  const google::protobuf::Descriptor* request_type = nullptr;
};

// {"code": "<CODE>", "message": "<message>"} with the code's HTTP status, or `http_status` when
// given (413 for RESOURCE_EXHAUSTED from the body limit, 405 for a wrong method).
HttpResponse ErrorResponse(const grpc::Status& status, int http_status = 0);

// Fills `request` from the JSON body, then the query parameters, then the path parameters; a path
// parameter that contradicts a value in the body, or a list nested in a repeated field's list
// (CheckNoNestedLists), is INVALID_ARGUMENT.
grpc::Status DecodeRpcRequest(const RouteRequest& route_request, google::protobuf::Message* request);

// 200 with `response` as JSON when `status` is OK, else ErrorResponse(status).
HttpResponse RpcResponse(const grpc::Status& status, const google::protobuf::Message& response);

template <typename Req, typename Resp>
Route RpcRoute(std::string method, std::string pattern, Access access, std::string name,
               std::function<grpc::Status(const Req&, Resp*)> rpc) {
  RouteHandler handler = [rpc = std::move(rpc)](const RouteRequest& route_request) {
    Req request;
    if (grpc::Status decoded = DecodeRpcRequest(route_request, &request); !decoded.ok()) {
      return ErrorResponse(decoded);
    }
    Resp response;
    const grpc::Status status = rpc(request, &response);
    return RpcResponse(status, response);
  };
  return Route{std::move(method), std::move(pattern), access, std::move(name), std::move(handler),
               Req::descriptor()};
}

class HttpRouter {
 public:
  // Checks the table: patterns well formed, parameters unique and (for RPC routes) naming request
  // fields, no (method, pattern) twice. `auth` and `metrics` must outlive the router.
  static Result<HttpRouter> Create(std::vector<Route> routes, const Authenticator* auth, ServerMetrics* metrics);

  // Thread-safe.
  HttpResponse Handle(const HttpRequest& request) const;

  // Before the body is read: the answer to a request that cannot succeed whatever its body — a bad
  // path, no route (404), a wrong method (405), a missing or wrong token (401) — recorded in the
  // metrics like any answer; none when the body should be read and Handle called. So a caller
  // without the token cannot hold a connection by sending a body slowly (issue 16).
  std::optional<HttpResponse> RefuseBeforeBody(const HttpRequest& head) const;

 private:
  struct Segment {
    std::string literal;  // the whole segment, or the suffix after a parameter
    std::string param;    // empty for a literal segment
  };
  struct CompiledRoute {
    Route route;
    std::vector<Segment> segments;
  };

  HttpRouter(std::vector<CompiledRoute> routes, const Authenticator* auth, ServerMetrics* metrics)
      : routes_(std::move(routes)), auth_(auth), metrics_(metrics) {}

  // The route a request goes to, with its path parameters, once its method and token are right.
  struct Resolved {
    const Route* route;
    std::vector<std::pair<std::string, std::string>> params;
  };

  static bool Match(const std::vector<Segment>& pattern, const std::vector<std::string_view>& segments,
                    std::vector<std::pair<std::string, std::string>>* params);
  // The route, or the answer refusing the request; `name` is set once a route matched.
  std::variant<HttpResponse, Resolved> Resolve(const HttpRequest& request, const std::string** name) const;
  HttpResponse Dispatch(const HttpRequest& request, Resolved resolved) const;
  void Record(const std::string* name, const HttpResponse& response, std::chrono::steady_clock::time_point start) const;

  std::vector<CompiledRoute> routes_;
  const Authenticator* auth_;
  ServerMetrics* metrics_;
};

}  // namespace comot::server
