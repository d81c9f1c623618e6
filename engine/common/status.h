// Status and Result<T>: errors as values, LevelDB style. Every fallible engine call returns one of
// these with a message that names what was wrong, so front ends can pass it to users unchanged.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>

namespace comot {

class Status {
 public:
  enum class Code { kOk, kInvalidArgument, kNotFound, kAlreadyExists, kFailedPrecondition, kCancelled, kInternal };

  Status() = default;
  static Status Ok() { return Status(); }
  static Status InvalidArgument(std::string message) {
    return Status(Code::kInvalidArgument, std::move(message));
  }
  static Status NotFound(std::string message) { return Status(Code::kNotFound, std::move(message)); }
  static Status AlreadyExists(std::string message) {
    return Status(Code::kAlreadyExists, std::move(message));
  }
  // A long computation stopped because its caller asked it to (a cancelled job).
  static Status Cancelled(std::string message) { return Status(Code::kCancelled, std::move(message)); }
  static Status FailedPrecondition(std::string message) {
    return Status(Code::kFailedPrecondition, std::move(message));
  }
  static Status Internal(std::string message) { return Status(Code::kInternal, std::move(message)); }

  bool ok() const { return code_ == Code::kOk; }
  Code code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  friend Status WithContext(std::string_view context, const Status& status);
  Status(Code code, std::string message) : code_(code), message_(std::move(message)) {}
  Code code_ = Code::kOk;
  std::string message_;
};

// Prefixes a Status's message with where it happened ("window 3 (gateway g1, sequence 7): …") while
// keeping its code, so a batch or seeding error still maps to the right gRPC / HTTP status.
inline Status WithContext(std::string_view context, const Status& status) {
  if (status.ok()) return status;
  return Status(status.code(), std::string(context) + status.message());
}

// Holds either a value or a non-OK Status.
template <typename T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  Result(Status status) : status_(std::move(status)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return value_.has_value(); }
  const Status& status() const { return status_; }
  T& value() & { return *value_; }
  const T& value() const& { return *value_; }
  T&& value() && { return std::move(*value_); }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  T& operator*() & { return *value_; }
  const T& operator*() const& { return *value_; }
  // By value on a temporary, so `for (auto& x : *Parse(...))` does not iterate a destroyed Result.
  T operator*() && { return std::move(*value_); }

 private:
  std::optional<T> value_;
  Status status_;
};

// The same for a Result: its value when OK.
template <typename T>
Result<T> WithContext(std::string_view context, Result<T> result) {
  if (result.ok()) return result;
  return WithContext(context, result.status());
}

}  // namespace comot

// Returns the Status of `expr` from the enclosing function unless it is OK.
#define COMOT_RETURN_IF_ERROR(expr)                 \
  do {                                              \
    if (::comot::Status status_ = (expr); !status_.ok()) return status_; \
  } while (0)
