// Turns a failed SQLite call into a comot::Status. Constraint failures become codes a caller can act
// on (a duplicate key is ALREADY_EXISTS, a CHECK is INVALID_ARGUMENT, a trigger's RAISE(ABORT) or a
// foreign key is FAILED_PRECONDITION); everything else is INTERNAL. The message carries SQLite's own
// explanation and the start of the SQL that failed, so a log line is enough to find the query.
#pragma once

#include <string_view>

#include "engine/common/status.h"

struct sqlite3;

namespace comot {

Status SqliteError(sqlite3* connection, int result_code, std::string_view sql);

}  // namespace comot
