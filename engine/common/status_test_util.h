// COMOT_EXPECT_OK / COMOT_ASSERT_OK for tests, in the manner of LevelDB's ASSERT_LEVELDB_OK: a
// failing check prints the Status's code and message instead of "Value of: x.ok() Actual: false".
// Takes a Status or a Result<T>.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "engine/common/status.h"

namespace comot::testing_support {

inline const char* CodeName(Status::Code code) {
  switch (code) {
    case Status::Code::kOk: return "OK";
    case Status::Code::kInvalidArgument: return "INVALID_ARGUMENT";
    case Status::Code::kNotFound: return "NOT_FOUND";
    case Status::Code::kAlreadyExists: return "ALREADY_EXISTS";
    case Status::Code::kFailedPrecondition: return "FAILED_PRECONDITION";
    case Status::Code::kCancelled: return "CANCELLED";
    case Status::Code::kInternal: return "INTERNAL";
  }
  return "UNKNOWN";
}

inline const Status& StatusOf(const Status& status) { return status; }
template <typename T>
const Status& StatusOf(const Result<T>& result) {
  return result.status();
}

inline ::testing::AssertionResult IsOk(const char* expression, const Status& status) {
  if (status.ok()) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << expression << " is " << CodeName(status.code()) << ": " << status.message();
}

}  // namespace comot::testing_support

#define COMOT_EXPECT_OK(expr) \
  EXPECT_PRED_FORMAT1(::comot::testing_support::IsOk, ::comot::testing_support::StatusOf(expr))
#define COMOT_ASSERT_OK(expr) \
  ASSERT_PRED_FORMAT1(::comot::testing_support::IsOk, ::comot::testing_support::StatusOf(expr))
