#include "storage/database.h"

#include <sqlite3.h>

#include <system_error>
#include <utility>

#include "storage/sqlite_error.h"

namespace comot {

Result<Database> Database::Open(const std::filesystem::path& path) {
  if (path.has_parent_path()) {
    std::error_code error;
    std::filesystem::create_directories(path.parent_path(), error);
    if (error) {
      return Status::InvalidArgument("database path " + path.string() + ": cannot create directory " +
                                     path.parent_path().string() + ": " + error.message());
    }
  }
  sqlite3* handle = nullptr;
  const int rc = sqlite3_open_v2(path.c_str(), &handle,
                                 SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX, nullptr);
  Database database(handle);  // owns the handle even when opening failed, so it is closed
  if (rc != SQLITE_OK) {
    return Status::InvalidArgument("database path " + path.string() + ": cannot open: " +
                                   (handle != nullptr ? sqlite3_errmsg(handle) : sqlite3_errstr(rc)));
  }
  sqlite3_extended_result_codes(handle, 1);
  return database;
}

Database::Database(Database&& other) noexcept : handle_(std::exchange(other.handle_, nullptr)) {}

Database& Database::operator=(Database&& other) noexcept {
  if (this != &other) {
    sqlite3_close_v2(handle_);
    handle_ = std::exchange(other.handle_, nullptr);
  }
  return *this;
}

Database::~Database() { sqlite3_close_v2(handle_); }

Status Database::Exec(std::string_view sql) {
  const std::string text(sql);
  const int rc = sqlite3_exec(handle_, text.c_str(), nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) return SqliteError(handle_, rc, sql);
  return Status::Ok();
}

Result<Statement> Database::Prepare(std::string_view sql) {
  sqlite3_stmt* handle = nullptr;
  const int rc = sqlite3_prepare_v3(handle_, sql.data(), static_cast<int>(sql.size()), 0, &handle, nullptr);
  if (rc != SQLITE_OK) {
    sqlite3_finalize(handle);
    return SqliteError(handle_, rc, sql);
  }
  return Statement(handle_, handle);
}

Result<std::int64_t> Database::QueryInt(std::string_view sql) {
  Result<Statement> statement = Prepare(sql);
  if (!statement.ok()) return statement.status();
  Result<bool> row = statement->Step();
  if (!row.ok()) return row.status();
  if (!*row) return Status::Internal("sqlite: query returned no row (in: " + std::string(sql) + ")");
  return statement->ColumnInt64(0);
}

Result<std::string> Database::QueryText(std::string_view sql) {
  Result<Statement> statement = Prepare(sql);
  if (!statement.ok()) return statement.status();
  Result<bool> row = statement->Step();
  if (!row.ok()) return row.status();
  if (!*row) return Status::Internal("sqlite: query returned no row (in: " + std::string(sql) + ")");
  return statement->ColumnText(0);
}

std::int64_t Database::LastInsertRowId() const { return sqlite3_last_insert_rowid(handle_); }

}  // namespace comot
