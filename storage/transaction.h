// One place that decides how a multi-row change becomes atomic: `body` runs between BEGIN IMMEDIATE
// and COMMIT, and any failure — from the body or from COMMIT itself — rolls everything back, so a
// caller can return early on the first error and be sure nothing it did before is left behind.
//
// IMMEDIATE takes the write lock up front. A deferred transaction that reads first and writes later
// can hit a lock upgrade conflict with another process that no busy timeout resolves; taking the lock
// at BEGIN turns that into an ordinary wait bounded by the busy timeout.
#pragma once

#include <functional>

#include "engine/common/status.h"
#include "storage/database.h"

namespace comot {

Status InTransaction(Database& database, const std::function<Status()>& body);

}  // namespace comot
