#include "server/http_router.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <exception>
#include <memory>
#include <optional>
#include <variant>

#include <google/protobuf/util/message_differencer.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "server/message_fields.h"
#include "contract/proto_json.h"
#include "contract/status_codes.h"

namespace comot::server {
namespace {

constexpr std::string_view kUnmatchedRouteName = "unmatched";
constexpr std::array<std::string_view, 5> kMethods = {"GET", "POST", "PUT", "PATCH", "DELETE"};

std::vector<std::string_view> Split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  while (true) {
    const size_t at = text.find(separator);
    parts.push_back(text.substr(0, at));
    if (at == std::string_view::npos) return parts;
    text.remove_prefix(at + 1);
  }
}

bool IsParamName(std::string_view name) {
  if (name.empty() || !(std::islower(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::islower(static_cast<unsigned char>(c)) || std::isdigit(static_cast<unsigned char>(c)) || c == '_';
  });
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// application/x-www-form-urlencoded: '+' is a space, %XX a byte.
std::optional<std::string> FormDecode(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '+') {
      out.push_back(' ');
    } else if (text[i] != '%') {
      out.push_back(text[i]);
    } else {
      if (i + 2 >= text.size()) return std::nullopt;
      const int hi = HexDigit(text[i + 1]), lo = HexDigit(text[i + 2]);
      if (hi < 0 || lo < 0) return std::nullopt;
      out.push_back(static_cast<char>(hi * 16 + lo));
      i += 2;
    }
  }
  return out;
}

grpc::Status ParseQuery(std::string_view query, std::vector<std::pair<std::string, std::string>>* params) {
  if (query.empty()) return grpc::Status::OK;
  for (std::string_view pair : Split(query, '&')) {
    if (pair.empty()) continue;
    const size_t equals = pair.find('=');
    const auto key = FormDecode(pair.substr(0, equals));
    const auto value = FormDecode(equals == std::string_view::npos ? "" : pair.substr(equals + 1));
    if (!key || !value || key->empty()) {
      return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                          "malformed query string near '" + std::string(pair) + "'");
    }
    params->emplace_back(*key, *value);
  }
  return grpc::Status::OK;
}

bool IsBlank(std::string_view text) {
  return std::all_of(text.begin(), text.end(), [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
}

}  // namespace

HttpResponse ErrorResponse(const grpc::Status& status, int http_status) {
  const nlohmann::json body = {{"code", contract::StatusCodeName(status.error_code())}, {"message", status.error_message()}};
  HttpResponse response;
  response.status = http_status != 0 ? http_status : contract::HttpStatusFor(status.error_code());
  response.code = status.error_code();
  // Messages may quote what a client sent; invalid UTF-8 in it must not make the error unprintable.
  response.body = body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (status.error_code() == grpc::StatusCode::UNAUTHENTICATED) {
    response.headers.emplace_back("WWW-Authenticate", "Bearer");
  }
  return response;
}

grpc::Status DecodeRpcRequest(const RouteRequest& route_request, google::protobuf::Message* request) {
  if (!IsBlank(route_request.http.body)) {
    const std::string& body = route_request.http.body;
    if (grpc::Status flat = CheckNoNestedLists(request->GetDescriptor(), body); !flat.ok()) return flat;
    if (grpc::Status parsed = contract::FromJson(body, request); !parsed.ok()) return parsed;
  }
  for (const auto& [name, value] : route_request.query_params) {
    if (grpc::Status set = SetFieldFromText(request, name, value); !set.ok()) return set;
  }
  const google::protobuf::Reflection* reflection = request->GetReflection();
  for (const auto& [name, value] : route_request.path_params) {
    const google::protobuf::FieldDescriptor* field = FindTextSettableField(request->GetDescriptor(), name);
    if (field != nullptr && reflection->HasField(*request, field)) {
      std::unique_ptr<google::protobuf::Message> from_path(request->New());
      if (grpc::Status set = SetFieldFromText(from_path.get(), name, value); !set.ok()) return set;
      google::protobuf::util::MessageDifferencer differencer;
      if (!differencer.CompareWithFields(*request, *from_path, {field}, {field})) {
        return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                            "field '" + field->name() + "' is '" + value +
                                "' in the path but has a different value in the body");
      }
    }
    if (grpc::Status set = SetFieldFromText(request, name, value); !set.ok()) return set;
  }
  return grpc::Status::OK;
}

HttpResponse RpcResponse(const grpc::Status& status, const google::protobuf::Message& response) {
  if (!status.ok()) return ErrorResponse(status);
  HttpResponse http;
  if (grpc::Status printed = contract::ToJson(response, &http.body); !printed.ok()) return ErrorResponse(printed);
  return http;
}

Result<HttpRouter> HttpRouter::Create(std::vector<Route> routes, const Authenticator* auth,
                                      ServerMetrics* metrics) {
  std::vector<CompiledRoute> compiled;
  for (Route& route : routes) {
    const std::string where = "route " + route.method + " " + route.pattern;
    if (std::find(kMethods.begin(), kMethods.end(), route.method) == kMethods.end()) {
      return Status::InvalidArgument(where + ": unsupported HTTP method");
    }
    if (route.pattern.size() < 2 || route.pattern.front() != '/') {
      return Status::InvalidArgument(where + ": a pattern starts with '/' and names at least one segment");
    }
    if (!route.handler) return Status::InvalidArgument(where + ": no handler");
    std::vector<Segment> segments;
    for (std::string_view text : Split(std::string_view(route.pattern).substr(1), '/')) {
      Segment segment;
      if (!text.empty() && text.front() == '{') {
        const size_t close = text.find('}');
        if (close == std::string_view::npos) return Status::InvalidArgument(where + ": unclosed '{'");
        segment.param = std::string(text.substr(1, close - 1));
        segment.literal = std::string(text.substr(close + 1));
        if (!IsParamName(segment.param)) {
          return Status::InvalidArgument(where + ": '" + segment.param + "' is not a parameter name");
        }
        if (!segment.literal.empty() && segment.literal.front() != ':') {
          return Status::InvalidArgument(where + ": only ':verb' may follow a parameter in its segment");
        }
        for (const Segment& other : segments) {
          if (other.param == segment.param) {
            return Status::InvalidArgument(where + ": parameter {" + segment.param + "} appears twice");
          }
        }
        if (route.request_type != nullptr) {
          const google::protobuf::FieldDescriptor* field = FindTextSettableField(route.request_type, segment.param);
          if (field == nullptr || field->is_repeated()) {
            return Status::InvalidArgument(where + ": {" + segment.param + "} is not a singular scalar field of " +
                                           route.request_type->full_name());
          }
        }
      } else {
        segment.literal = std::string(text);
      }
      if (segment.param.empty() && segment.literal.empty()) return Status::InvalidArgument(where + ": empty segment");
      if (segment.literal.find_first_of("{}") != std::string::npos) {
        return Status::InvalidArgument(where + ": stray brace");
      }
      segments.push_back(std::move(segment));
    }
    for (const CompiledRoute& other : compiled) {
      if (other.route.method == route.method && other.route.pattern == route.pattern) {
        return Status::InvalidArgument(where + " is defined twice");
      }
    }
    compiled.push_back({std::move(route), std::move(segments)});
  }
  return HttpRouter(std::move(compiled), auth, metrics);
}

bool HttpRouter::Match(const std::vector<Segment>& pattern, const std::vector<std::string_view>& segments,
                       std::vector<std::pair<std::string, std::string>>* params) {
  if (pattern.size() != segments.size()) return false;
  params->clear();
  for (size_t i = 0; i < pattern.size(); ++i) {
    const Segment& want = pattern[i];
    const std::string_view have = segments[i];
    if (want.param.empty()) {
      if (have != want.literal) return false;
      continue;
    }
    if (have.size() <= want.literal.size() || !have.ends_with(want.literal)) return false;
    const std::string_view value = have.substr(0, have.size() - want.literal.size());
    if (value.find(':') != std::string_view::npos) return false;
    params->emplace_back(want.param, std::string(value));
  }
  return true;
}

HttpResponse HttpRouter::Handle(const HttpRequest& request) const {
  const auto start = std::chrono::steady_clock::now();
  const std::string* name = nullptr;
  HttpResponse response;
  try {
    std::variant<HttpResponse, Resolved> resolved = Resolve(request, &name);
    response = std::holds_alternative<HttpResponse>(resolved)
                   ? std::move(std::get<HttpResponse>(resolved))
                   : Dispatch(request, std::move(std::get<Resolved>(resolved)));
  } catch (const std::exception& e) {
    spdlog::error("HTTP {} {}: handler failed: {}", request.method, request.path, e.what());
    response = ErrorResponse(grpc::Status(grpc::StatusCode::INTERNAL, "internal error"));
  }
  Record(name, response, start);
  return response;
}

std::optional<HttpResponse> HttpRouter::RefuseBeforeBody(const HttpRequest& head) const {
  const auto start = std::chrono::steady_clock::now();
  const std::string* name = nullptr;
  std::variant<HttpResponse, Resolved> resolved = Resolve(head, &name);
  if (!std::holds_alternative<HttpResponse>(resolved)) return std::nullopt;
  Record(name, std::get<HttpResponse>(resolved), start);
  return std::move(std::get<HttpResponse>(resolved));
}

void HttpRouter::Record(const std::string* name, const HttpResponse& response,
                        std::chrono::steady_clock::time_point start) const {
  const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
  metrics_->RecordRequest(Transport::kHttp, name != nullptr ? std::string_view(*name) : kUnmatchedRouteName,
                          response.code, elapsed.count());
}

std::variant<HttpResponse, HttpRouter::Resolved> HttpRouter::Resolve(const HttpRequest& request,
                                                                     const std::string** name) const {
  if (request.path.empty() || request.path.front() != '/') {
    return ErrorResponse(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "the path must start with '/'"));
  }
  const std::vector<std::string_view> segments = Split(std::string_view(request.path).substr(1), '/');
  std::vector<std::string> allowed;
  std::vector<std::pair<std::string, std::string>> params;
  for (const CompiledRoute& compiled : routes_) {
    if (!Match(compiled.segments, segments, &params)) continue;
    const Route& route = compiled.route;
    if (route.method != request.method) {
      if (std::find(allowed.begin(), allowed.end(), route.method) == allowed.end()) allowed.push_back(route.method);
      continue;
    }
    *name = &route.name;
    if (grpc::Status auth = auth_->Check(route.access, request.authorization, Caller{route.name, request.peer});
        !auth.ok()) {
      return ErrorResponse(auth);
    }
    return Resolved{&route, std::move(params)};
  }
  if (!allowed.empty()) {
    std::string allow;
    for (const std::string& method : allowed) allow += (allow.empty() ? "" : ", ") + method;
    HttpResponse response = ErrorResponse(
        grpc::Status(grpc::StatusCode::UNIMPLEMENTED, request.method + " is not allowed on " + request.path +
                                                          "; allowed: " + allow),
        405);
    response.headers.emplace_back("Allow", allow);
    return response;
  }
  return ErrorResponse(grpc::Status(grpc::StatusCode::NOT_FOUND, "no route for " + request.method + " " + request.path));
}

HttpResponse HttpRouter::Dispatch(const HttpRequest& request, Resolved resolved) const {
  if (request.body_limit_exceeded != 0) {
    return ErrorResponse(grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                                      "the request body exceeds the server's limit of " +
                                          std::to_string(request.body_limit_exceeded) + " bytes"),
                         413);
  }
  RouteRequest route_request{request, std::move(resolved.params), {}};
  if (grpc::Status query = ParseQuery(request.query, &route_request.query_params); !query.ok()) {
    return ErrorResponse(query);
  }
  return resolved.route->handler(route_request);
}

}  // namespace comot::server
