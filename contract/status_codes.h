// grpc::StatusCode in the HTTP front end: the HTTP status each code maps to (the mapping
// grpc-gateway and Google's HTTP APIs use), and the code's canonical name, which appears in JSON
// error bodies and as the `code` label of comot_requests_total on both transports.
#pragma once

#include <string_view>

#include <grpcpp/support/status.h>

namespace comot::server {

// OK 200, INVALID_ARGUMENT / OUT_OF_RANGE 400, UNAUTHENTICATED 401, PERMISSION_DENIED 403,
// NOT_FOUND 404, ALREADY_EXISTS / ABORTED 409, FAILED_PRECONDITION 412, RESOURCE_EXHAUSTED 429,
// CANCELLED 499 (nginx's "client closed request"), UNIMPLEMENTED 501, UNAVAILABLE 503,
// DEADLINE_EXCEEDED 504, everything else 500.
int HttpStatusFor(grpc::StatusCode code);

// "OK", "INVALID_ARGUMENT", …, as in the gRPC specification.
std::string_view StatusCodeName(grpc::StatusCode code);

}  // namespace comot::server
