// Opening, configuration and the checks every part of the store shares. The tables' operations live
// in store_<table>.cc beside this file.
#include "storage/store.h"

#include <string>

#include "storage/schema.h"
#include "storage/validation.h"

namespace comot {
namespace {

// Pragmas that are per connection and must be set before any transaction.
Status Configure(Database& database) {
  if (Status s = database.Exec("PRAGMA busy_timeout = " + std::to_string(kBusyTimeoutMilliseconds)); !s.ok()) {
    return s;
  }
  Result<std::string> journal_mode = database.QueryText("PRAGMA journal_mode = WAL");
  if (!journal_mode.ok()) return journal_mode.status();
  if (*journal_mode != "wal") {
    return Status::FailedPrecondition("database cannot use write-ahead logging (journal_mode stays '" +
                                      *journal_mode + "'); put it on a local file system");
  }
  if (Status s = database.Exec("PRAGMA synchronous = FULL"); !s.ok()) return s;
  if (Status s = database.Exec("PRAGMA foreign_keys = ON"); !s.ok()) return s;
  Result<std::int64_t> foreign_keys = database.QueryInt("PRAGMA foreign_keys");
  if (!foreign_keys.ok()) return foreign_keys.status();
  if (*foreign_keys != 1) return Status::FailedPrecondition("this SQLite build does not enforce foreign keys");
  return Status::Ok();
}

}  // namespace

Result<std::unique_ptr<Store>> Store::Open(const std::filesystem::path& path, StoreOptions options) {
  Result<Database> database = Database::Open(path);
  if (!database.ok()) return database.status();
  if (Status s = Configure(*database); !s.ok()) return s;
  if (Status s = ApplyMigrations(*database, SchemaMigrations()); !s.ok()) {
    const std::string message = path.string() + ": " + s.message();
    return s.code() == Status::Code::kFailedPrecondition ? Status::FailedPrecondition(message)
                                                         : Status::Internal(message);
  }
  std::unique_ptr<Store> store(new Store(std::move(*database), std::move(options)));
  Result<int> recovered = store->RecoverInterruptedJobs();
  if (!recovered.ok()) return recovered.status();
  return store;
}

Result<StorageSettings> Store::Settings() {
  std::lock_guard lock(mutex_);
  StorageSettings settings;
  Result<std::string> journal_mode = database_.QueryText("PRAGMA journal_mode");
  if (!journal_mode.ok()) return journal_mode.status();
  settings.journal_mode = *journal_mode;
  for (auto [pragma, value] : {std::pair{"PRAGMA synchronous", &settings.synchronous},
                               std::pair{"PRAGMA busy_timeout", &settings.busy_timeout_ms},
                               std::pair{"PRAGMA user_version", &settings.schema_version}}) {
    Result<std::int64_t> read = database_.QueryInt(pragma);
    if (!read.ok()) return read.status();
    *value = static_cast<int>(*read);
  }
  Result<std::int64_t> foreign_keys = database_.QueryInt("PRAGMA foreign_keys");
  if (!foreign_keys.ok()) return foreign_keys.status();
  settings.foreign_keys = *foreign_keys == 1;
  return settings;
}

Status Store::RequirePlatformLocked(std::string_view name) {
  if (Status s = ValidatePlatformName(name); !s.ok()) return s;
  Result<Statement> query = database_.Prepare("SELECT 1 FROM platforms WHERE name = ?");
  if (!query.ok()) return query.status();
  query->BindAll(name);
  Result<bool> found = query->Step();
  if (!found.ok()) return found.status();
  if (!*found) return Status::NotFound("platform '" + std::string(name) + "' not found");
  return Status::Ok();
}

}  // namespace comot
