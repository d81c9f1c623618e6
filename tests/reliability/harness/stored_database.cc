#include "tests/reliability/harness/stored_database.h"

#include <algorithm>

namespace comot::reliability {

Result<StoredDatabase> StoredDatabase::Open(const std::filesystem::path& db) {
  std::error_code error;
  if (!std::filesystem::is_regular_file(db, error)) return Status::NotFound("no database file " + db.string());
  Result<Database> database = Database::Open(db);
  if (!database.ok()) return database.status();
  // A running comotd may hold the write lock for a moment; a reader then waits rather than fails.
  if (Status waited = database->Exec("PRAGMA busy_timeout = 10000"); !waited.ok()) return waited;
  return StoredDatabase(std::move(*database));
}

Result<std::string> StoredDatabase::IntegrityCheck() {
  Result<Statement> check = database_.Prepare("PRAGMA integrity_check");
  if (!check.ok()) return check.status();
  std::string lines;
  while (true) {
    Result<bool> row = check->Step();
    if (!row.ok()) return row.status();
    if (!*row) return lines;
    lines += (lines.empty() ? "" : "; ") + check->ColumnText(0);
  }
}

Result<std::map<std::string, std::vector<std::int64_t>>> StoredDatabase::Sequences() {
  Result<Statement> query =
      database_.Prepare("SELECT gateway_id, sequence FROM telemetry_windows ORDER BY gateway_id, sequence");
  if (!query.ok()) return query.status();
  std::map<std::string, std::vector<std::int64_t>> sequences;
  while (true) {
    Result<bool> row = query->Step();
    if (!row.ok()) return row.status();
    if (!*row) return sequences;
    sequences[query->ColumnText(0)].push_back(query->ColumnInt64(1));
  }
}

Result<std::vector<std::string>> StoredDatabase::MiscountedPlatforms() {
  Result<Statement> query = database_.Prepare(
      "SELECT p.name, p.window_count, (SELECT COUNT(*) FROM telemetry_windows w WHERE w.platform = p.name) "
      "FROM platforms p");
  if (!query.ok()) return query.status();
  std::vector<std::string> miscounted;
  while (true) {
    Result<bool> row = query->Step();
    if (!row.ok()) return row.status();
    if (!*row) return miscounted;
    if (query->ColumnInt64(1) != query->ColumnInt64(2)) {
      miscounted.push_back(query->ColumnText(0) + ": " + std::to_string(query->ColumnInt64(1)) + " counted, " +
                           std::to_string(query->ColumnInt64(2)) + " stored");
    }
  }
}

std::string CheckSender(const std::string& sender, const std::vector<std::int64_t>& stored,
                        const std::vector<std::uint64_t>& acknowledged) {
  for (size_t i = 0; i < stored.size(); ++i) {
    const auto expected = static_cast<std::int64_t>(i + 1);
    if (stored[i] == expected) continue;
    return sender + ": sequence " + std::to_string(expected) +
           (stored[i] < expected ? " stored twice" : " missing though " + std::to_string(stored[i]) + " is stored");
  }
  const std::uint64_t highest = acknowledged.empty() ? 0 : *std::max_element(acknowledged.begin(), acknowledged.end());
  if (highest > stored.size()) {
    return sender + ": sequence " + std::to_string(highest) + " was acknowledged, the store holds 1 … " +
           std::to_string(stored.size());
  }
  return "";
}

Result<std::map<std::string, std::vector<std::int64_t>>> IntactSequences(const std::filesystem::path& db) {
  Result<StoredDatabase> database = StoredDatabase::Open(db);
  if (!database.ok()) return database.status();
  const Result<std::string> integrity = database->IntegrityCheck();
  if (!integrity.ok()) return integrity.status();
  if (*integrity != "ok") return Status::Internal("integrity_check: " + *integrity);
  const Result<std::vector<std::string>> miscounted = database->MiscountedPlatforms();
  if (!miscounted.ok()) return miscounted.status();
  if (!miscounted->empty()) return Status::Internal("window counters wrong: " + miscounted->front());
  return database->Sequences();
}

}  // namespace comot::reliability
