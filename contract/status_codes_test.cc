// One table per use of a status code: HTTP status, canonical name, exit status of the CLIs.
#include "contract/status_codes.h"

#include <gtest/gtest.h>

namespace comot::contract {
namespace {

using grpc::StatusCode;

TEST(StatusCodes, MapToTheHttpStatusOfGoogleApis) {
  EXPECT_EQ(HttpStatusFor(StatusCode::OK), 200);
  EXPECT_EQ(HttpStatusFor(StatusCode::INVALID_ARGUMENT), 400);
  EXPECT_EQ(HttpStatusFor(StatusCode::OUT_OF_RANGE), 400);
  EXPECT_EQ(HttpStatusFor(StatusCode::UNAUTHENTICATED), 401);
  EXPECT_EQ(HttpStatusFor(StatusCode::PERMISSION_DENIED), 403);
  EXPECT_EQ(HttpStatusFor(StatusCode::NOT_FOUND), 404);
  EXPECT_EQ(HttpStatusFor(StatusCode::ALREADY_EXISTS), 409);
  EXPECT_EQ(HttpStatusFor(StatusCode::FAILED_PRECONDITION), 412);
  EXPECT_EQ(HttpStatusFor(StatusCode::RESOURCE_EXHAUSTED), 429);
  EXPECT_EQ(HttpStatusFor(StatusCode::CANCELLED), 499);
  EXPECT_EQ(HttpStatusFor(StatusCode::UNAVAILABLE), 503);
  EXPECT_EQ(HttpStatusFor(StatusCode::DEADLINE_EXCEEDED), 504);
  EXPECT_EQ(HttpStatusFor(StatusCode::INTERNAL), 500);
  EXPECT_EQ(HttpStatusFor(StatusCode::DATA_LOSS), 500);
}

TEST(StatusCodes, HaveTheirCanonicalNames) {
  EXPECT_EQ(StatusCodeName(StatusCode::OK), "OK");
  EXPECT_EQ(StatusCodeName(StatusCode::FAILED_PRECONDITION), "FAILED_PRECONDITION");
  EXPECT_EQ(StatusCodeName(StatusCode::UNAUTHENTICATED), "UNAUTHENTICATED");
  EXPECT_EQ(StatusCodeName(StatusCode::DO_NOT_USE), "UNKNOWN");
}

TEST(StatusCodes, GiveOneExitStatusPerClassOfError) {
  EXPECT_EQ(ExitCodeFor(StatusCode::NOT_FOUND), 3);
  EXPECT_EQ(ExitCodeFor(StatusCode::INVALID_ARGUMENT), 4);
  EXPECT_EQ(ExitCodeFor(StatusCode::OUT_OF_RANGE), 4);
  EXPECT_EQ(ExitCodeFor(StatusCode::UNAUTHENTICATED), 5);
  EXPECT_EQ(ExitCodeFor(StatusCode::PERMISSION_DENIED), 5);
  EXPECT_EQ(ExitCodeFor(StatusCode::FAILED_PRECONDITION), 6);
  EXPECT_EQ(ExitCodeFor(StatusCode::UNAVAILABLE), 7);
  EXPECT_EQ(ExitCodeFor(StatusCode::DEADLINE_EXCEEDED), 7);
  EXPECT_EQ(ExitCodeFor(StatusCode::ALREADY_EXISTS), 8);
  EXPECT_EQ(ExitCodeFor(StatusCode::ABORTED), 8);
  EXPECT_EQ(ExitCodeFor(StatusCode::INTERNAL), exit_code::kOther);
}

}  // namespace
}  // namespace comot::contract
