#include "storage/schema.h"

#include <array>
#include <string>

#include "storage/transaction.h"

namespace comot {
namespace {

// Version 1. STRICT tables make SQLite enforce the declared column types. The CHECK constraints repeat
// the store's own validation so that rows written by any other tool obey the same rules; their names
// are the messages a violation reports.
constexpr std::string_view kInitialSchema = R"sql(
CREATE TABLE platforms (
  name TEXT PRIMARY KEY NOT NULL
    CONSTRAINT "platform name must be 1-64 characters of a-z, 0-9, _ and -"
    CHECK (length(name) BETWEEN 1 AND 64 AND name NOT GLOB '*[^a-z0-9_-]*'),
  description_json TEXT NOT NULL
    CONSTRAINT "description_json must be valid JSON" CHECK (json_valid(description_json)),
  presets_json TEXT NOT NULL
    CONSTRAINT "presets_json must be valid JSON" CHECK (json_valid(presets_json)),
  created_at INTEGER NOT NULL
) STRICT;

CREATE TABLE behaviours (
  id INTEGER PRIMARY KEY,
  platform TEXT NOT NULL REFERENCES platforms(name),
  name TEXT NOT NULL CONSTRAINT "behaviour name must not be empty" CHECK (length(name) > 0),
  origin TEXT NOT NULL
    CONSTRAINT "origin must be preset, tuned or telemetry" CHECK (origin IN ('preset', 'tuned', 'telemetry')),
  label TEXT NOT NULL
    CONSTRAINT "label must be random, collective or unlabelled"
    CHECK (label IN ('random', 'collective', 'unlabelled')),
  ws REAL NOT NULL, wa REAL NOT NULL, wc REAL NOT NULL,
  vmax REAL NOT NULL, vmin REAL NOT NULL,
  rs REAL NOT NULL, rc REAL NOT NULL, ra REAL NOT NULL,
  ps REAL NOT NULL, pc REAL NOT NULL, pa REAL NOT NULL,
  created_at INTEGER NOT NULL,
  UNIQUE (platform, name)
) STRICT;

CREATE TABLE telemetry_windows (
  id INTEGER PRIMARY KEY,
  platform TEXT NOT NULL REFERENCES platforms(name),
  behaviour_id INTEGER REFERENCES behaviours(id),
  gateway_id TEXT NOT NULL CONSTRAINT "gateway_id must not be empty" CHECK (length(gateway_id) > 0),
  sequence INTEGER NOT NULL CONSTRAINT "sequence must not be negative" CHECK (sequence >= 0),
  robots INTEGER NOT NULL CONSTRAINT "robots must be positive" CHECK (robots > 0),
  frames INTEGER NOT NULL CONSTRAINT "frames must be positive" CHECK (frames > 0),
  tick_seconds REAL NOT NULL CONSTRAINT "tick_seconds must be positive" CHECK (tick_seconds > 0),
  label TEXT CONSTRAINT "window label must be random or collective when set"
    CHECK (label IS NULL OR label IN ('random', 'collective')),
  frames_blob BLOB NOT NULL
    CONSTRAINT "frames_blob must hold 16 bytes per robot and frame, plus 8 per frame with seconds"
    CHECK (length(frames_blob) IN (robots * frames * 16, robots * frames * 16 + frames * 8)),
  received_at INTEGER NOT NULL,
  UNIQUE (gateway_id, sequence)
) STRICT;
CREATE INDEX telemetry_windows_by_platform ON telemetry_windows (platform, behaviour_id);

CREATE TABLE jobs (
  id TEXT PRIMARY KEY NOT NULL CONSTRAINT "job id must not be empty" CHECK (length(id) > 0),
  kind TEXT NOT NULL CONSTRAINT "job kind must be grow or rebuild" CHECK (kind IN ('grow', 'rebuild')),
  platform TEXT NOT NULL REFERENCES platforms(name),
  state TEXT NOT NULL
    CONSTRAINT "job state must be queued, running, succeeded, failed or cancelled"
    CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled')),
  progress REAL NOT NULL CONSTRAINT "job progress must be within [0, 1]" CHECK (progress BETWEEN 0 AND 1),
  message TEXT NOT NULL,
  spec_json TEXT NOT NULL CONSTRAINT "spec_json must be valid JSON" CHECK (json_valid(spec_json)),
  result_json TEXT NOT NULL CONSTRAINT "result_json must be valid JSON" CHECK (json_valid(result_json)),
  created_at INTEGER NOT NULL,
  updated_at INTEGER NOT NULL
) STRICT;
CREATE INDEX jobs_by_state ON jobs (state);

CREATE TABLE library_versions (
  platform TEXT NOT NULL REFERENCES platforms(name),
  version INTEGER NOT NULL CONSTRAINT "library version must be positive" CHECK (version > 0),
  created_at INTEGER NOT NULL,
  library_json TEXT NOT NULL CONSTRAINT "library_json must be valid JSON" CHECK (json_valid(library_json)),
  transfer_mode TEXT NOT NULL,
  feature_view TEXT NOT NULL,
  selection TEXT NOT NULL,
  source_statistics_id TEXT NOT NULL,
  random_count INTEGER NOT NULL CONSTRAINT "random_count must not be negative" CHECK (random_count >= 0),
  collective_count INTEGER NOT NULL
    CONSTRAINT "collective_count must not be negative" CHECK (collective_count >= 0),
  origin TEXT NOT NULL
    CONSTRAINT "library origin must be rebuild, grow or import" CHECK (origin IN ('rebuild', 'grow', 'import')),
  job_id TEXT REFERENCES jobs(id),
  note TEXT NOT NULL,
  PRIMARY KEY (platform, version)
) STRICT;
CREATE TRIGGER library_versions_are_immutable_on_update BEFORE UPDATE ON library_versions
BEGIN SELECT RAISE(ABORT, 'library versions are immutable: add a new version instead'); END;
CREATE TRIGGER library_versions_are_immutable_on_delete BEFORE DELETE ON library_versions
BEGIN SELECT RAISE(ABORT, 'library versions are immutable: they cannot be deleted'); END;

CREATE TABLE active_versions (
  platform TEXT PRIMARY KEY NOT NULL REFERENCES platforms(name),
  version INTEGER NOT NULL,
  activated_at INTEGER NOT NULL,
  FOREIGN KEY (platform, version) REFERENCES library_versions (platform, version)
) STRICT;

CREATE TABLE growth_history (
  id INTEGER PRIMARY KEY,
  platform TEXT NOT NULL REFERENCES platforms(name),
  iteration INTEGER NOT NULL CONSTRAINT "iteration must not be negative" CHECK (iteration >= 0),
  library_version INTEGER NOT NULL,
  random_count INTEGER NOT NULL CONSTRAINT "random_count must not be negative" CHECK (random_count >= 0),
  collective_count INTEGER NOT NULL
    CONSTRAINT "collective_count must not be negative" CHECK (collective_count >= 0),
  metrics_json TEXT NOT NULL CONSTRAINT "metrics_json must be valid JSON" CHECK (json_valid(metrics_json)),
  created_at INTEGER NOT NULL,
  FOREIGN KEY (platform, library_version) REFERENCES library_versions (platform, version)
) STRICT;
CREATE INDEX growth_history_by_platform ON growth_history (platform, id);
CREATE TRIGGER growth_history_is_append_only_on_update BEFORE UPDATE ON growth_history
BEGIN SELECT RAISE(ABORT, 'growth history is append-only: it cannot be changed'); END;
CREATE TRIGGER growth_history_is_append_only_on_delete BEFORE DELETE ON growth_history
BEGIN SELECT RAISE(ABORT, 'growth history is append-only: it cannot be deleted'); END;

CREATE TABLE artefacts (
  name TEXT PRIMARY KEY NOT NULL CONSTRAINT "artefact name must not be empty" CHECK (length(name) > 0),
  hash TEXT NOT NULL CONSTRAINT "artefact hash must not be empty" CHECK (length(hash) > 0),
  content TEXT NOT NULL,
  loaded_at INTEGER NOT NULL
) STRICT;
)sql";

constexpr std::array<Migration, 1> kMigrations = {{
    {"platforms, behaviours, telemetry windows, jobs, library versions, active versions, growth history, "
     "artefacts",
     kInitialSchema},
}};

}  // namespace

std::span<const Migration> SchemaMigrations() { return kMigrations; }

Status ApplyMigrations(Database& database, std::span<const Migration> migrations) {
  Result<std::int64_t> version = database.QueryInt("PRAGMA user_version");
  if (!version.ok()) return version.status();
  const auto known = static_cast<std::int64_t>(migrations.size());
  if (*version > known) {
    return Status::FailedPrecondition("database schema version " + std::to_string(*version) +
                                      " is newer than this build of comot knows (" + std::to_string(known) +
                                      "); use a newer comot or another database file");
  }
  if (*version < 0) {
    return Status::FailedPrecondition("database schema version " + std::to_string(*version) +
                                      " is negative: this is not a comot database");
  }
  for (std::int64_t next = *version + 1; next <= known; ++next) {
    const Migration& migration = migrations[static_cast<std::size_t>(next - 1)];
    Status applied = InTransaction(database, [&] {
      if (Status s = database.Exec(migration.sql); !s.ok()) return s;
      return database.Exec("PRAGMA user_version = " + std::to_string(next));
    });
    if (!applied.ok()) {
      return Status::Internal("schema migration " + std::to_string(next) + " (" +
                              std::string(migration.description) + ") failed: " + applied.message());
    }
  }
  return Status::Ok();
}

}  // namespace comot
