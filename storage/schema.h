// The database schema as an ordered list of migrations, tracked by SQLite's `PRAGMA user_version`:
// a file at version k has had migrations 1..k applied. Opening applies the missing ones, each in its
// own transaction together with the version bump, so a crash or a failing step leaves the file at the
// last complete version. A file whose version is newer than this build knows was written by a newer
// comot and is refused rather than misread.
//
// Migrations are append-only: once a step has shipped it is never edited, a change is a new step.
#pragma once

#include <span>
#include <string_view>

#include "engine/common/status.h"
#include "storage/database.h"

namespace comot {

struct Migration {
  std::string_view description;
  std::string_view sql;
  // The step drops and recreates a table that others reference, so it runs with foreign keys off
  // and checks them before it commits.
  bool rebuilds_tables = false;
};

// comot's migrations, oldest first; the schema version of a fully migrated file is their count.
std::span<const Migration> SchemaMigrations();

// Brings `database` from its current user_version up to migrations.size().
Status ApplyMigrations(Database& database, std::span<const Migration> migrations);

}  // namespace comot
