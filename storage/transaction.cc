#include "storage/transaction.h"

namespace comot {

Status InTransaction(Database& database, const std::function<Status()>& body) {
  if (Status begun = database.Exec("BEGIN IMMEDIATE"); !begun.ok()) return begun;
  Status status = body();
  if (status.ok()) status = database.Exec("COMMIT");
  if (!status.ok()) {
    // Keeps the first error: a failed rollback (the connection may already have rolled back on its
    // own, e.g. after SQLITE_FULL) says nothing the caller needs.
    (void)database.Exec("ROLLBACK");
  }
  return status;
}

}  // namespace comot
