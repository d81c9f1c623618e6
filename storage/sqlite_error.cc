#include "storage/sqlite_error.h"

#include <sqlite3.h>

#include <string>

namespace comot {
namespace {

constexpr std::size_t kSqlExcerptLength = 120;

std::string Excerpt(std::string_view sql) {
  std::string excerpt(sql.substr(0, kSqlExcerptLength));
  for (char& c : excerpt) {
    if (c == '\n') c = ' ';
  }
  return sql.size() > kSqlExcerptLength ? excerpt + "…" : excerpt;
}

}  // namespace

Status SqliteError(sqlite3* connection, int result_code, std::string_view sql) {
  const int extended = connection != nullptr ? sqlite3_extended_errcode(connection) : result_code;
  const std::string explanation = connection != nullptr ? sqlite3_errmsg(connection) : sqlite3_errstr(result_code);
  const std::string message = explanation + " (in: " + Excerpt(sql) + ")";
  switch (extended) {
    case SQLITE_CONSTRAINT_UNIQUE:
    case SQLITE_CONSTRAINT_PRIMARYKEY:
      return Status::AlreadyExists(message);
    case SQLITE_CONSTRAINT_CHECK:
    case SQLITE_CONSTRAINT_NOTNULL:
    case SQLITE_CONSTRAINT_DATATYPE:
      return Status::InvalidArgument(message);
    case SQLITE_CONSTRAINT_TRIGGER:
    case SQLITE_CONSTRAINT_FOREIGNKEY:
      return Status::FailedPrecondition(message);
    default:
      return Status::Internal("sqlite: " + message);
  }
}

}  // namespace comot
