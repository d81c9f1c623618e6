// Statement: one compiled SQL statement with positional parameter binding (1-based, as in SQLite) and
// typed column readers (0-based). Binding never fails on its own: the first binding error is kept and
// reported by the next Step, so call sites read as a plain list of values followed by one check.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/status.h"

struct sqlite3;
struct sqlite3_stmt;

namespace comot {

class Statement {
 public:
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&& other) noexcept;
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  ~Statement();

  void Bind(int index, std::int64_t value);
  void Bind(int index, int value) { Bind(index, static_cast<std::int64_t>(value)); }
  void Bind(int index, double value);
  void Bind(int index, std::string_view text);
  void Bind(int index, const std::string& text) { Bind(index, std::string_view(text)); }
  void Bind(int index, std::span<const std::uint8_t> blob);
  void Bind(int index, const std::vector<std::uint8_t>& blob) { Bind(index, std::span<const std::uint8_t>(blob)); }
  void BindNull(int index);
  template <typename T>
  void Bind(int index, const std::optional<T>& value) {
    if (value) {
      Bind(index, *value);
    } else {
      BindNull(index);
    }
  }

  // Binds every argument in order to parameters 1, 2, 3, …
  template <typename... Values>
  void BindAll(const Values&... values) {
    int index = 0;
    (Bind(++index, values), ...);
  }

  // Advances to the next row: true when a row is available, false when the statement is done.
  // Constraint violations map to codes a caller can act on: UNIQUE / PRIMARY KEY → kAlreadyExists,
  // CHECK → kInvalidArgument, a trigger's RAISE(ABORT) → kFailedPrecondition; anything else kInternal.
  Result<bool> Step();

  // Steps a statement that must finish without returning rows (INSERT, UPDATE, DELETE).
  Status Run();

  bool ColumnIsNull(int column) const;
  std::int64_t ColumnInt64(int column) const;
  int ColumnInt(int column) const;
  double ColumnDouble(int column) const;
  std::string ColumnText(int column) const;
  std::optional<std::string> ColumnOptionalText(int column) const;
  std::optional<std::int64_t> ColumnOptionalInt64(int column) const;
  std::vector<std::uint8_t> ColumnBlob(int column) const;

 private:
  friend class Database;
  Statement(sqlite3* connection, sqlite3_stmt* handle) : connection_(connection), handle_(handle) {}

  void KeepFirstBindError(int rc, int index);
  Status ErrorStatus(int rc) const;

  sqlite3* connection_ = nullptr;
  sqlite3_stmt* handle_ = nullptr;
  Status bind_error_;
};

}  // namespace comot
