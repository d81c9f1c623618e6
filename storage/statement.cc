#include "storage/statement.h"

#include <sqlite3.h>

#include <utility>

#include "storage/sqlite_error.h"

namespace comot {

Statement::Statement(Statement&& other) noexcept
    : connection_(std::exchange(other.connection_, nullptr)),
      handle_(std::exchange(other.handle_, nullptr)),
      bind_error_(std::move(other.bind_error_)) {}

Statement& Statement::operator=(Statement&& other) noexcept {
  if (this != &other) {
    sqlite3_finalize(handle_);
    connection_ = std::exchange(other.connection_, nullptr);
    handle_ = std::exchange(other.handle_, nullptr);
    bind_error_ = std::move(other.bind_error_);
  }
  return *this;
}

Statement::~Statement() { sqlite3_finalize(handle_); }

void Statement::KeepFirstBindError(int rc, int index) {
  if (rc == SQLITE_OK || !bind_error_.ok()) return;
  bind_error_ = Status::Internal("sqlite: cannot bind parameter " + std::to_string(index) + ": " +
                                 sqlite3_errstr(rc) + " (in: " + sqlite3_sql(handle_) + ")");
}

void Statement::Bind(int index, std::int64_t value) {
  KeepFirstBindError(sqlite3_bind_int64(handle_, index, value), index);
}

void Statement::Bind(int index, double value) {
  KeepFirstBindError(sqlite3_bind_double(handle_, index, value), index);
}

void Statement::Bind(int index, std::string_view text) {
  KeepFirstBindError(sqlite3_bind_text64(handle_, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8),
                     index);
}

void Statement::Bind(int index, std::span<const std::uint8_t> blob) {
  // A zero-length blob must still be a BLOB, not NULL, so it gets a non-null pointer.
  static constexpr std::uint8_t kEmpty = 0;
  KeepFirstBindError(
      sqlite3_bind_blob64(handle_, index, blob.empty() ? &kEmpty : blob.data(), blob.size(), SQLITE_TRANSIENT),
      index);
}

void Statement::BindNull(int index) { KeepFirstBindError(sqlite3_bind_null(handle_, index), index); }

Result<bool> Statement::Step() {
  if (!bind_error_.ok()) return bind_error_;
  const int rc = sqlite3_step(handle_);
  if (rc == SQLITE_ROW) return true;
  if (rc == SQLITE_DONE) return false;
  return ErrorStatus(rc);
}

Status Statement::Run() {
  Result<bool> row = Step();
  if (!row.ok()) return row.status();
  if (*row) return Status::Internal(std::string("sqlite: statement unexpectedly returned a row (in: ") +
                                    sqlite3_sql(handle_) + ")");
  return Status::Ok();
}

Status Statement::ErrorStatus(int rc) const {
  // sqlite3_reset makes the connection report the statement's own error code and message.
  sqlite3_reset(handle_);
  return SqliteError(connection_, rc, sqlite3_sql(handle_));
}

bool Statement::ColumnIsNull(int column) const { return sqlite3_column_type(handle_, column) == SQLITE_NULL; }

std::int64_t Statement::ColumnInt64(int column) const { return sqlite3_column_int64(handle_, column); }

int Statement::ColumnInt(int column) const { return sqlite3_column_int(handle_, column); }

double Statement::ColumnDouble(int column) const { return sqlite3_column_double(handle_, column); }

std::string Statement::ColumnText(int column) const {
  const auto* text = reinterpret_cast<const char*>(sqlite3_column_text(handle_, column));
  if (text == nullptr) return {};
  return std::string(text, static_cast<std::size_t>(sqlite3_column_bytes(handle_, column)));
}

std::optional<std::string> Statement::ColumnOptionalText(int column) const {
  if (ColumnIsNull(column)) return std::nullopt;
  return ColumnText(column);
}

std::optional<std::int64_t> Statement::ColumnOptionalInt64(int column) const {
  if (ColumnIsNull(column)) return std::nullopt;
  return ColumnInt64(column);
}

std::vector<std::uint8_t> Statement::ColumnBlob(int column) const {
  const auto* data = static_cast<const std::uint8_t*>(sqlite3_column_blob(handle_, column));
  const auto size = static_cast<std::size_t>(sqlite3_column_bytes(handle_, column));
  if (data == nullptr) return {};
  return std::vector<std::uint8_t>(data, data + size);
}

}  // namespace comot
