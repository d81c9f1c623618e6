// The one shape of every unary call, shared by the gRPC services and the HTTP routes:
//
//   check the token (gRPC: ServeUnary; HTTP: the router, by the route's access)
//   → convert the request (proto → core) → call the core → convert the answer back (core → proto)
//   → map the status (comot::Status → grpc::Status; HTTP then maps that to its status code).
//
// Handlers are member functions `grpc::Status Api::Method(const Req&, Resp*)` of the per-service
// API classes (library_api.h, …); both front ends call the same ones, which is why they cannot
// disagree. Answer() is the tail every handler ends with.
#pragma once

#include <string>
#include <type_traits>
#include <utility>

#include <grpcpp/server_context.h>
#include <grpcpp/support/status.h>

#include "engine/common/status.h"
#include "server/api_methods.h"
#include "server/auth.h"
#include "server/grpc_status.h"
#include "server/http_router.h"

namespace comot::server {

template <typename Api, typename Req, typename Resp>
using ApiHandler = grpc::Status (Api::*)(const Req&, Resp*);

// The core's answer into `response` through `convert(const T&, Resp*)`, which may itself fail
// (returning a Status) or not (returning void).
template <typename T, typename Resp, typename Convert>
grpc::Status Answer(const Result<T>& result, Resp* response, Convert&& convert) {
  if (!result.ok()) return ToGrpcStatus(result.status());
  if constexpr (std::is_void_v<decltype(convert(*result, response))>) {
    convert(*result, response);
    return grpc::Status::OK;
  } else {
    return ToGrpcStatus(convert(*result, response));
  }
}

// A gRPC unary method body: the token check for `method`, then the handler.
template <typename Api, typename Req, typename Resp>
grpc::Status ServeUnary(const Authenticator& auth, const ApiMethod& method, const grpc::ServerContext& context,
                        Api& api, ApiHandler<Api, Req, Resp> handler, const Req& request, Resp* response) {
  if (grpc::Status allowed = auth.Check(method.access, context, method.name); !allowed.ok()) return allowed;
  return (api.*handler)(request, response);
}

// The HTTP twin of `method`: the router checks the token by the same access, then the handler.
template <typename Api, typename Req, typename Resp>
Route ApiRoute(std::string http_method, std::string pattern, const ApiMethod& method, Api& api,
               ApiHandler<Api, Req, Resp> handler) {
  return RpcRoute<Req, Resp>(std::move(http_method), std::move(pattern), method.access, std::string(method.name),
                             [&api, handler](const Req& request, Resp* response) {
                               return (api.*handler)(request, response);
                             });
}

}  // namespace comot::server
