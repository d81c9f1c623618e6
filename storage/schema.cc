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

// Version 2. Library versions gain the summary a listing shows without parsing each library (class
// mix of the source, build metrics, the windows it was built from); existing rows take theirs from
// their own documents — the one update the immutability trigger is lifted for — and 0 windows, which
// the first release did not record.
// Window counts per platform and behaviour, kept by triggers, so listing platforms and
// behaviours reads a counter instead of counting a table that grows with every window (GET
// /v1/platforms fell from 2 100 to 6 requests/s at 1.7 M windows). Counting by trigger keeps the
// counters exact whoever inserts or deletes, and windows become immutable so no update can move a
// window between counters. Behaviours gain the origin "sampled" (drawn uniformly within the bounds by
// a growth job); SQLite cannot alter a CHECK, so the table is rebuilt (foreign keys off, see
// Migration::rebuilds_tables) with the same ids.
constexpr std::string_view kWindowCountsAndSampledBehaviours = R"sql(
CREATE TABLE behaviours_v2 (
  id INTEGER PRIMARY KEY,
  platform TEXT NOT NULL REFERENCES platforms(name),
  name TEXT NOT NULL CONSTRAINT "behaviour name must not be empty" CHECK (length(name) > 0),
  origin TEXT NOT NULL
    CONSTRAINT "origin must be preset, sampled, tuned or telemetry"
    CHECK (origin IN ('preset', 'sampled', 'tuned', 'telemetry')),
  label TEXT NOT NULL
    CONSTRAINT "label must be random, collective or unlabelled"
    CHECK (label IN ('random', 'collective', 'unlabelled')),
  ws REAL NOT NULL, wa REAL NOT NULL, wc REAL NOT NULL,
  vmax REAL NOT NULL, vmin REAL NOT NULL,
  rs REAL NOT NULL, rc REAL NOT NULL, ra REAL NOT NULL,
  ps REAL NOT NULL, pc REAL NOT NULL, pa REAL NOT NULL,
  created_at INTEGER NOT NULL,
  window_count INTEGER NOT NULL DEFAULT 0
    CONSTRAINT "behaviour window_count must not be negative" CHECK (window_count >= 0),
  UNIQUE (platform, name)
) STRICT;
INSERT INTO behaviours_v2 (id, platform, name, origin, label, ws, wa, wc, vmax, vmin, rs, rc, ra, ps, pc, pa,
                           created_at, window_count)
  SELECT b.id, b.platform, b.name, b.origin, b.label, b.ws, b.wa, b.wc, b.vmax, b.vmin, b.rs, b.rc, b.ra, b.ps,
         b.pc, b.pa, b.created_at, (SELECT COUNT(*) FROM telemetry_windows w WHERE w.behaviour_id = b.id)
  FROM behaviours b;
DROP TABLE behaviours;
ALTER TABLE behaviours_v2 RENAME TO behaviours;
CREATE INDEX behaviours_by_label ON behaviours (platform, label);

ALTER TABLE platforms ADD COLUMN window_count INTEGER NOT NULL DEFAULT 0
  CONSTRAINT "platform window_count must not be negative" CHECK (window_count >= 0);
UPDATE platforms SET window_count = (SELECT COUNT(*) FROM telemetry_windows w WHERE w.platform = platforms.name);

CREATE TRIGGER telemetry_windows_are_counted_on_insert AFTER INSERT ON telemetry_windows
BEGIN
  UPDATE platforms SET window_count = window_count + 1 WHERE name = NEW.platform;
  UPDATE behaviours SET window_count = window_count + 1 WHERE id = NEW.behaviour_id;
END;
CREATE TRIGGER telemetry_windows_are_counted_on_delete AFTER DELETE ON telemetry_windows
BEGIN
  UPDATE platforms SET window_count = window_count - 1 WHERE name = OLD.platform;
  UPDATE behaviours SET window_count = window_count - 1 WHERE id = OLD.behaviour_id;
END;
CREATE TRIGGER telemetry_windows_are_immutable BEFORE UPDATE ON telemetry_windows
BEGIN SELECT RAISE(ABORT, 'telemetry windows are immutable: store a new window instead'); END;

ALTER TABLE library_versions ADD COLUMN balance TEXT NOT NULL DEFAULT 'class_balanced';
ALTER TABLE library_versions ADD COLUMN source_structured_share REAL NOT NULL DEFAULT 0.5
  CONSTRAINT "source_structured_share must be within [0, 1]" CHECK (source_structured_share BETWEEN 0 AND 1);
ALTER TABLE library_versions ADD COLUMN window_count INTEGER NOT NULL DEFAULT 0
  CONSTRAINT "library window_count must not be negative" CHECK (window_count >= 0);
ALTER TABLE library_versions ADD COLUMN build_seconds REAL NOT NULL DEFAULT 0;
ALTER TABLE library_versions ADD COLUMN robot_rows INTEGER NOT NULL DEFAULT 0
  CONSTRAINT "robot_rows must not be negative" CHECK (robot_rows >= 0);
ALTER TABLE library_versions ADD COLUMN mean_parameter_kld REAL NOT NULL DEFAULT 0;
ALTER TABLE library_versions ADD COLUMN mean_feature_kld REAL NOT NULL DEFAULT 0;
DROP TRIGGER library_versions_are_immutable_on_update;
UPDATE library_versions SET
  balance = coalesce(json_extract(library_json, '$.balance'), 'class_balanced'),
  source_structured_share = coalesce(json_extract(library_json, '$.source_structured_share'), 0.5),
  build_seconds = coalesce(json_extract(library_json, '$.metrics.build_seconds'), 0),
  robot_rows = coalesce(json_extract(library_json, '$.metrics.robot_rows'), 0),
  mean_parameter_kld = coalesce(json_extract(library_json, '$.metrics.mean_config_kld'), 0),
  mean_feature_kld = coalesce(json_extract(library_json, '$.metrics.mean_feature_kld'), 0);
CREATE TRIGGER library_versions_are_immutable_on_update BEFORE UPDATE ON library_versions
BEGIN SELECT RAISE(ABORT, 'library versions are immutable: add a new version instead'); END;
)sql";

// Version 3. Library versions gain the configuration transfer they were built with (issue 12 adds
// "grounded" and makes it the default), taken for existing rows from their documents ("algorithm1",
// the only one before "bounds", when a document does not say). Growth steps record how the tuned
// behaviour was judged (issue 12): the label it was
// stored with, the library-free ground truth's share of collective windows (NULL for a step the
// paper's unverified loop took), the library's own structured fraction beside it (until now only in
// metrics_json), and whether the step tuned a uniform draw. Rows of earlier releases were unverified
// and added as collective, which is what their defaults say; their structured fraction comes from
// their metrics — the one update the append-only trigger is lifted for.
constexpr std::string_view kConfigurationsAndVerifiedGrowthSteps = R"sql(
ALTER TABLE library_versions ADD COLUMN configuration TEXT NOT NULL DEFAULT 'algorithm1'
  CONSTRAINT "configuration must not be empty" CHECK (length(configuration) > 0);
DROP TRIGGER library_versions_are_immutable_on_update;
UPDATE library_versions SET configuration = coalesce(json_extract(library_json, '$.configuration'), 'algorithm1');
CREATE TRIGGER library_versions_are_immutable_on_update BEFORE UPDATE ON library_versions
BEGIN SELECT RAISE(ABORT, 'library versions are immutable: add a new version instead'); END;

ALTER TABLE growth_history ADD COLUMN label TEXT NOT NULL DEFAULT 'collective'
  CONSTRAINT "growth label must be random or collective" CHECK (label IN ('random', 'collective'));
ALTER TABLE growth_history ADD COLUMN ground_truth_share REAL
  CONSTRAINT "ground_truth_share must be within [0, 1] when set"
  CHECK (ground_truth_share IS NULL OR ground_truth_share BETWEEN 0 AND 1);
ALTER TABLE growth_history ADD COLUMN library_structured_fraction REAL NOT NULL DEFAULT 0
  CONSTRAINT "library_structured_fraction must be within [0, 1]" CHECK (library_structured_fraction BETWEEN 0 AND 1);
ALTER TABLE growth_history ADD COLUMN explored INTEGER NOT NULL DEFAULT 0
  CONSTRAINT "explored must be 0 or 1" CHECK (explored IN (0, 1));
DROP TRIGGER growth_history_is_append_only_on_update;
UPDATE growth_history SET library_structured_fraction =
  min(1, max(0, coalesce(json_extract(metrics_json, '$.tuned_structured_fraction'), 0)));
CREATE TRIGGER growth_history_is_append_only_on_update BEFORE UPDATE ON growth_history
BEGIN SELECT RAISE(ABORT, 'growth history is append-only: it cannot be changed'); END;
)sql";

// Version 4. Jobs gain the state "interrupted" (issue 16): a job the server stopped — shut down while
// it ran, or found running after a crash — was "cancelled" or "failed", indistinguishable from a
// user's cancel or a real failure. SQLite cannot alter a CHECK, so the table is rebuilt (foreign keys
// off: library versions reference jobs) with the same rows; jobs an earlier release marked failed at
// a restart take the new state.
constexpr std::string_view kInterruptedJobs = R"sql(
CREATE TABLE jobs_v4 (
  id TEXT PRIMARY KEY NOT NULL CONSTRAINT "job id must not be empty" CHECK (length(id) > 0),
  kind TEXT NOT NULL CONSTRAINT "job kind must be grow or rebuild" CHECK (kind IN ('grow', 'rebuild')),
  platform TEXT NOT NULL REFERENCES platforms(name),
  state TEXT NOT NULL
    CONSTRAINT "job state must be queued, running, succeeded, failed, cancelled or interrupted"
    CHECK (state IN ('queued', 'running', 'succeeded', 'failed', 'cancelled', 'interrupted')),
  progress REAL NOT NULL CONSTRAINT "job progress must be within [0, 1]" CHECK (progress BETWEEN 0 AND 1),
  message TEXT NOT NULL,
  spec_json TEXT NOT NULL CONSTRAINT "spec_json must be valid JSON" CHECK (json_valid(spec_json)),
  result_json TEXT NOT NULL CONSTRAINT "result_json must be valid JSON" CHECK (json_valid(result_json)),
  created_at INTEGER NOT NULL,
  updated_at INTEGER NOT NULL
) STRICT;
INSERT INTO jobs_v4 (id, kind, platform, state, progress, message, spec_json, result_json, created_at, updated_at)
  SELECT id, kind, platform,
         CASE WHEN state = 'failed' AND message = 'interrupted by server restart' THEN 'interrupted' ELSE state END,
         progress, message, spec_json, result_json, created_at, updated_at
  FROM jobs;
DROP TABLE jobs;
ALTER TABLE jobs_v4 RENAME TO jobs;
CREATE INDEX jobs_by_state ON jobs (state);
)sql";

constexpr std::array<Migration, 4> kMigrations = {{
    {"platforms, behaviours, telemetry windows, jobs, library versions, active versions, growth history, "
     "artefacts",
     kInitialSchema, false},
    {"window counts per platform and behaviour; sampled behaviours; immutable windows; library version summaries",
     kWindowCountsAndSampledBehaviours, true},
    {"library versions record their configuration transfer; growth steps record the tuned behaviour's label, "
     "ground-truth share, library fraction and exploration",
     kConfigurationsAndVerifiedGrowthSteps, false},
    {"jobs the server stopped are marked interrupted", kInterruptedJobs, true},
}};

// Runs one migration and its version bump as one transaction. A migration that rebuilds a table
// needs foreign keys off while the old table is dropped (SQLite's documented procedure: the pragma is
// a no-op inside a transaction, so it is switched around it) and proves before committing that every
// reference still resolves.
Status ApplyMigration(Database& database, const Migration& migration, std::int64_t version) {
  if (migration.rebuilds_tables) {
    if (Status s = database.Exec("PRAGMA foreign_keys = OFF"); !s.ok()) return s;
  }
  Status applied = InTransaction(database, [&] {
    if (Status s = database.Exec(migration.sql); !s.ok()) return s;
    if (migration.rebuilds_tables) {
      Result<std::int64_t> dangling = database.QueryInt("SELECT COUNT(*) FROM pragma_foreign_key_check");
      if (!dangling.ok()) return dangling.status();
      if (*dangling != 0) {
        return Status::Internal(std::to_string(*dangling) + " rows would reference missing rows after the rebuild");
      }
    }
    return database.Exec("PRAGMA user_version = " + std::to_string(version));
  });
  if (migration.rebuilds_tables) {
    if (Status s = database.Exec("PRAGMA foreign_keys = ON"); !s.ok() && applied.ok()) return s;
  }
  return applied;
}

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
    if (Status applied = ApplyMigration(database, migration, next); !applied.ok()) {
      return Status::Internal("schema migration " + std::to_string(next) + " (" +
                              std::string(migration.description) + ") failed: " + applied.message());
    }
  }
  return Status::Ok();
}

}  // namespace comot
