// grpc::StatusCode beyond gRPC, one table for every program: the HTTP status each code maps to in
// comotd's HTTP front end (the mapping grpc-gateway and Google's HTTP APIs use), the code's canonical
// name, which appears in JSON error bodies and as the `code` label of comot_requests_total on both
// transports, and the exit status of the command-line programs (comotctl, comot-gateway) when the
// server answers with it.
#pragma once

#include <string_view>

#include <grpcpp/support/status.h>

namespace comot::contract {

// OK 200, INVALID_ARGUMENT / OUT_OF_RANGE 400, UNAUTHENTICATED 401, PERMISSION_DENIED 403,
// NOT_FOUND 404, ALREADY_EXISTS / ABORTED 409, FAILED_PRECONDITION 412, RESOURCE_EXHAUSTED 429,
// CANCELLED 499 (nginx's "client closed request"), UNIMPLEMENTED 501, UNAVAILABLE 503,
// DEADLINE_EXCEEDED 504, everything else 500.
int HttpStatusFor(grpc::StatusCode code);

// "OK", "INVALID_ARGUMENT", …, as in the gRPC specification.
std::string_view StatusCodeName(grpc::StatusCode code);

// Exit statuses of the command-line programs. 2 is CLI11's for bad flags.
namespace exit_code {
inline constexpr int kOther = 1;
inline constexpr int kBadFlags = 2;
inline constexpr int kNotFound = 3;
inline constexpr int kInvalidArgument = 4;
inline constexpr int kUnauthenticated = 5;
inline constexpr int kFailedPrecondition = 6;
inline constexpr int kUnavailable = 7;
inline constexpr int kAlreadyExists = 8;
}  // namespace exit_code

// NOT_FOUND 3, INVALID_ARGUMENT / OUT_OF_RANGE 4, UNAUTHENTICATED / PERMISSION_DENIED 5,
// FAILED_PRECONDITION 6, UNAVAILABLE / DEADLINE_EXCEEDED 7, ALREADY_EXISTS / ABORTED 8, else 1.
int ExitCodeFor(grpc::StatusCode code);

}  // namespace comot::contract
