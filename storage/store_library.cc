// Immutable library versions, the active-version pointer (rollback), and growth history.
#include <cmath>
#include <string>
#include <utility>

#include "storage/store.h"
#include "storage/transaction.h"
#include "storage/validation.h"

namespace comot {
namespace {

constexpr std::string_view kVersionColumns =
    "platform, version, created_at, library_json, transfer_mode, feature_view, selection, source_statistics_id, "
    "random_count, collective_count, origin, job_id, note, balance, source_structured_share, window_count, "
    "build_seconds, robot_rows, mean_parameter_kld, mean_feature_kld, configuration";
constexpr std::string_view kGrowthColumns =
    "id, platform, iteration, library_version, random_count, collective_count, metrics_json, created_at, label, "
    "ground_truth_share, library_structured_fraction, explored";

LibraryVersionRecord ReadVersion(const Statement& row) {
  LibraryVersionRecord version;
  version.platform = row.ColumnText(0);
  version.version = row.ColumnInt(1);
  version.created_at_ms = row.ColumnInt64(2);
  version.library_json = row.ColumnText(3);
  version.mode = row.ColumnText(4);
  version.view = row.ColumnText(5);
  version.selection = row.ColumnText(6);
  version.source_statistics_id = row.ColumnText(7);
  version.random_count = row.ColumnInt(8);
  version.collective_count = row.ColumnInt(9);
  version.origin = row.ColumnText(10);
  version.job_id = row.ColumnOptionalText(11);
  version.note = row.ColumnText(12);
  version.balance = row.ColumnText(13);
  version.source_structured_share = row.ColumnDouble(14);
  version.window_count = row.ColumnInt64(15);
  version.build_seconds = row.ColumnDouble(16);
  version.robot_rows = row.ColumnInt64(17);
  version.mean_parameter_kld = row.ColumnDouble(18);
  version.mean_feature_kld = row.ColumnDouble(19);
  version.configuration = row.ColumnText(20);
  return version;
}

GrowthRecord ReadGrowth(const Statement& row) {
  GrowthRecord entry{row.ColumnInt64(0), row.ColumnText(1), row.ColumnInt(2), row.ColumnInt(3),
                     row.ColumnInt(4),   row.ColumnInt(5),  row.ColumnText(6), row.ColumnInt64(7)};
  entry.label = row.ColumnText(8);
  if (!row.ColumnIsNull(9)) entry.ground_truth_share = row.ColumnDouble(9);
  entry.library_structured_fraction = row.ColumnDouble(10);
  entry.explored = row.ColumnInt(11) != 0;
  return entry;
}

bool IsShare(double value) { return value >= 0.0 && value <= 1.0; }  // false for NaN

Status ValidateCounts(int random_count, int collective_count) {
  if (random_count < 0) return Status::InvalidArgument("random_count must not be negative");
  if (collective_count < 0) return Status::InvalidArgument("collective_count must not be negative");
  return Status::Ok();
}

Status ValidateVersionFields(const LibraryVersionRecord& version) {
  if (Status s = ValidateName("mode", version.mode); !s.ok()) return s;
  if (Status s = ValidateName("view", version.view); !s.ok()) return s;
  if (Status s = ValidateName("selection", version.selection); !s.ok()) return s;
  if (Status s = ValidateName("balance", version.balance); !s.ok()) return s;
  if (Status s = ValidateName("configuration", version.configuration); !s.ok()) return s;
  if (!(version.source_structured_share >= 0.0 && version.source_structured_share <= 1.0)) {
    return Status::InvalidArgument("source_structured_share must be within [0, 1]");
  }
  if (version.window_count < 0) return Status::InvalidArgument("window_count must not be negative");
  if (version.robot_rows < 0) return Status::InvalidArgument("robot_rows must not be negative");
  for (const auto& [field, value] : {std::pair{"build_seconds", version.build_seconds},
                                     std::pair{"mean_parameter_kld", version.mean_parameter_kld},
                                     std::pair{"mean_feature_kld", version.mean_feature_kld}}) {
    if (!std::isfinite(value)) return Status::InvalidArgument(std::string(field) + " must be finite");
  }
  if (Status s = ValidateName("source_statistics_id", version.source_statistics_id); !s.ok()) return s;
  if (Status s = ValidateOneOf("origin", version.origin, kLibraryOrigins); !s.ok()) return s;
  if (version.job_id) {
    if (Status s = ValidateIdentifier("job_id", *version.job_id); !s.ok()) return s;
  }
  return ValidateCounts(version.random_count, version.collective_count);
}

std::string NoSuchVersion(std::string_view platform, int version) {
  return "platform '" + std::string(platform) + "' has no library version " + std::to_string(version);
}

// Whether the platform has that version; the platform itself must exist.
Result<bool> HasVersion(Database& database, std::string_view platform, int version) {
  Result<Statement> query = database.Prepare("SELECT 1 FROM library_versions WHERE platform = ? AND version = ?");
  if (!query.ok()) return query.status();
  query->BindAll(platform, version);
  return query->Step();
}

}  // namespace

Result<int> Store::InsertLibraryVersionLocked(LibraryVersionRecord version) {
  if (Status s = ValidateVersionFields(version); !s.ok()) return s;
  if (Status s = RequirePlatformLocked(version.platform); !s.ok()) return s;
  if (version.job_id) {
    Result<JobRecord> job = GetJobLocked(*version.job_id);
    if (!job.ok()) return job.status();
  }
  Result<Statement> next = database_.Prepare(
      "SELECT COALESCE(MAX(version), 0) + 1 FROM library_versions WHERE platform = ?");
  if (!next.ok()) return next.status();
  next->BindAll(version.platform);
  if (Result<bool> row = next->Step(); !row.ok()) return row.status();
  version.version = next->ColumnInt(0);
  version.created_at_ms = Now();

  Result<Statement> insert = database_.Prepare(
      "INSERT INTO library_versions (" + std::string(kVersionColumns) +
      ") VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!insert.ok()) return insert.status();
  insert->BindAll(version.platform, version.version, version.created_at_ms, version.library_json, version.mode,
                  version.view, version.selection, version.source_statistics_id, version.random_count,
                  version.collective_count, version.origin, version.job_id, version.note, version.balance,
                  version.source_structured_share, version.window_count, version.build_seconds, version.robot_rows,
                  version.mean_parameter_kld, version.mean_feature_kld, version.configuration);
  if (Status s = insert->Run(); !s.ok()) return s;
  return version.version;
}

Status Store::ActivateLocked(std::string_view platform, int version) {
  if (Status s = RequirePlatformLocked(platform); !s.ok()) return s;
  Result<bool> exists = HasVersion(database_, platform, version);
  if (!exists.ok()) return exists.status();
  if (!*exists) return Status::NotFound(NoSuchVersion(platform, version));
  Result<Statement> upsert = database_.Prepare(
      "INSERT INTO active_versions (platform, version, activated_at) VALUES (?, ?, ?) "
      "ON CONFLICT (platform) DO UPDATE SET version = excluded.version, activated_at = excluded.activated_at");
  if (!upsert.ok()) return upsert.status();
  upsert->BindAll(platform, version, Now());
  return upsert->Run();
}

Result<int> Store::AddLibraryVersion(LibraryVersionRecord version) {
  std::lock_guard lock(mutex_);
  int number = 0;
  Status status = InTransaction(database_, [&]() -> Status {
    Result<int> added = InsertLibraryVersionLocked(std::move(version));
    if (!added.ok()) return added.status();
    number = *added;
    return Status::Ok();
  });
  if (!status.ok()) return status;
  return number;
}

Result<int> Store::InsertAndActivateLibraryVersionLocked(LibraryVersionRecord version) {
  const std::string platform = version.platform;
  Result<int> added = InsertLibraryVersionLocked(std::move(version));
  if (!added.ok()) return added.status();
  if (Status s = ActivateLocked(platform, *added); !s.ok()) return s;
  return *added;
}

Result<int> Store::AddLibraryVersionAndActivate(LibraryVersionRecord version) {
  std::lock_guard lock(mutex_);
  int number = 0;
  Status status = InTransaction(database_, [&]() -> Status {
    Result<int> added = InsertAndActivateLibraryVersionLocked(std::move(version));
    if (!added.ok()) return added.status();
    number = *added;
    return Status::Ok();
  });
  if (!status.ok()) return status;
  return number;
}

Result<std::vector<LibraryVersionRecord>> Store::ListLibraryVersions(std::string_view platform) {
  std::lock_guard lock(mutex_);
  if (Status s = RequirePlatformLocked(platform); !s.ok()) return s;
  Result<Statement> query = database_.Prepare("SELECT " + std::string(kVersionColumns) +
                                              " FROM library_versions WHERE platform = ? ORDER BY version");
  if (!query.ok()) return query.status();
  query->BindAll(platform);
  std::vector<LibraryVersionRecord> versions;
  for (;;) {
    Result<bool> row = query->Step();
    if (!row.ok()) return row.status();
    if (!*row) return versions;
    versions.push_back(ReadVersion(*query));
  }
}

Result<LibraryVersionRecord> Store::GetLibraryVersion(std::string_view platform, int version) {
  std::lock_guard lock(mutex_);
  if (Status s = RequirePlatformLocked(platform); !s.ok()) return s;
  Result<Statement> query = database_.Prepare("SELECT " + std::string(kVersionColumns) +
                                              " FROM library_versions WHERE platform = ? AND version = ?");
  if (!query.ok()) return query.status();
  query->BindAll(platform, version);
  Result<bool> found = query->Step();
  if (!found.ok()) return found.status();
  if (!*found) return Status::NotFound(NoSuchVersion(platform, version));
  return ReadVersion(*query);
}

Status Store::SetActiveVersion(std::string_view platform, int version) {
  std::lock_guard lock(mutex_);
  return InTransaction(database_, [&] { return ActivateLocked(platform, version); });
}

Result<std::optional<int>> Store::ActiveVersion(std::string_view platform) {
  std::lock_guard lock(mutex_);
  if (Status s = RequirePlatformLocked(platform); !s.ok()) return s;
  Result<Statement> query = database_.Prepare("SELECT version FROM active_versions WHERE platform = ?");
  if (!query.ok()) return query.status();
  query->BindAll(platform);
  Result<bool> found = query->Step();
  if (!found.ok()) return found.status();
  if (!*found) return std::optional<int>();
  return std::optional<int>(query->ColumnInt(0));
}

Result<GrowthRecord> Store::AppendGrowth(GrowthRecord entry) {
  std::lock_guard lock(mutex_);
  return AppendGrowthLocked(std::move(entry));
}

Result<GrowthRecord> Store::AppendGrowthLocked(GrowthRecord entry) {
  if (entry.iteration < 0) return Status::InvalidArgument("iteration must not be negative");
  if (Status s = ValidateCounts(entry.random_count, entry.collective_count); !s.ok()) return s;
  if (Status s = ValidateOneOf("label", entry.label, kWindowLabels); !s.ok()) return s;
  if (entry.ground_truth_share && !IsShare(*entry.ground_truth_share)) {
    return Status::InvalidArgument("ground_truth_share must be within [0, 1]");
  }
  if (!IsShare(entry.library_structured_fraction)) {
    return Status::InvalidArgument("library_structured_fraction must be within [0, 1]");
  }
  if (Status s = RequirePlatformLocked(entry.platform); !s.ok()) return s;
  Result<bool> exists = HasVersion(database_, entry.platform, entry.library_version);
  if (!exists.ok()) return exists.status();
  if (!*exists) return Status::NotFound("library_version: " + NoSuchVersion(entry.platform, entry.library_version));
  entry.created_at_ms = Now();
  Result<Statement> insert = database_.Prepare(
      "INSERT INTO growth_history (platform, iteration, library_version, random_count, collective_count, "
      "metrics_json, created_at, label, ground_truth_share, library_structured_fraction, explored) "
      "VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  if (!insert.ok()) return insert.status();
  insert->BindAll(entry.platform, entry.iteration, entry.library_version, entry.random_count,
                  entry.collective_count, entry.metrics_json, entry.created_at_ms, entry.label,
                  entry.ground_truth_share, entry.library_structured_fraction, entry.explored ? 1 : 0);
  if (Status s = insert->Run(); !s.ok()) return s;
  entry.id = database_.LastInsertRowId();
  return entry;
}

Result<std::vector<GrowthRecord>> Store::ListGrowth(std::string_view platform) {
  std::lock_guard lock(mutex_);
  if (Status s = RequirePlatformLocked(platform); !s.ok()) return s;
  Result<Statement> query = database_.Prepare("SELECT " + std::string(kGrowthColumns) +
                                              " FROM growth_history WHERE platform = ? ORDER BY id");
  if (!query.ok()) return query.status();
  query->BindAll(platform);
  std::vector<GrowthRecord> entries;
  for (;;) {
    Result<bool> row = query->Step();
    if (!row.ok()) return row.status();
    if (!*row) return entries;
    entries.push_back(ReadGrowth(*query));
  }
}

}  // namespace comot
