// Database: the one place that owns a raw sqlite3 connection. The rest of storage/ talks SQL through
// this wrapper and Statement, so every SQLite error becomes a comot::Status that names the failing SQL
// and SQLite's own explanation, and no handle can leak or be closed twice.
//
// A Database is not thread-safe by itself (it is opened with SQLITE_OPEN_NOMUTEX): the Store that owns
// it serialises every call behind its own mutex, which makes SQLite's per-connection mutex redundant.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "engine/common/status.h"
#include "storage/statement.h"

struct sqlite3;

namespace comot {

class Database {
 public:
  // Opens (creating if missing) the SQLite file at `path`; its parent directories are created too.
  static Result<Database> Open(const std::filesystem::path& path);

  Database(Database&& other) noexcept;
  Database& operator=(Database&& other) noexcept;
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;
  ~Database();

  // Runs one or more SQL statements that return no rows the caller needs (DDL, PRAGMA assignments).
  Status Exec(std::string_view sql);

  // Compiles one statement; its parameters are bound and its rows read through Statement.
  Result<Statement> Prepare(std::string_view sql);

  // Runs a single-row, single-column query (e.g. "PRAGMA user_version") and returns that column.
  Result<std::int64_t> QueryInt(std::string_view sql);
  Result<std::string> QueryText(std::string_view sql);

  // The rowid of the last successful INSERT on this connection.
  std::int64_t LastInsertRowId() const;

 private:
  explicit Database(sqlite3* handle) : handle_(handle) {}

  sqlite3* handle_ = nullptr;
};

}  // namespace comot
