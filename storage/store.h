// Store: comot's persistent state in one SQLite file — platforms, behaviours, telemetry windows,
// transfer-library versions and the active-version pointer, growth history, jobs and loaded
// artefacts (DESIGN §4, issue 6). The server's service core is its only user; the front ends never
// see SQL.
//
// Guarantees:
//  - Every call that changes more than one row runs in one transaction: it either happens completely
//    or leaves the file as it was (e.g. a batch of windows with one bad window stores none).
//  - Library versions are immutable and growth history is append-only, enforced by SQL triggers, so
//    not even a hand-written UPDATE through another connection can rewrite history.
//  - Telemetry ingestion is idempotent on (gateway id, sequence): a gateway that retries after a lost
//    acknowledgement gets the same acknowledgement and the window is stored once.
//  - The file runs in WAL mode with synchronous=FULL (a committed call survives power loss), foreign
//    keys on and a 5 s busy timeout; its schema is migrated by `PRAGMA user_version` (storage/schema.h).
//
// Thread safety: all methods may be called from any thread. The store holds one connection and a
// mutex around every call. SQLite admits one writer at a time anyway and every call here is a handful
// of indexed statements, so a connection per call would add open-and-configure cost to each request
// and contention between our own threads (SQLITE_BUSY) without adding write throughput. The cost is
// that a large read (ListWindows of a big platform) briefly delays writers; if profiles ever show
// that, a pool of read-only connections — which WAL lets run beside the writer — is the next step.
//
// One server process owns a database file: opening marks the jobs a previous process left queued or
// running as failed (RecoverInterruptedJobs), because nothing is running them any more.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/status.h"
#include "engine/platform/presets.h"
#include "storage/clock.h"
#include "storage/database.h"
#include "storage/records.h"

namespace comot {

inline constexpr std::string_view kDefaultDatabasePath = "./var/comot.db";
inline constexpr int kBusyTimeoutMilliseconds = 5000;
inline constexpr std::string_view kInterruptedJobMessage = "interrupted by server restart";

struct StoreOptions {
  UnixMillisClock clock = SystemUnixMillis;
};

// What the connection actually runs with, read back from SQLite, for start-up logs and tests.
struct StorageSettings {
  std::string journal_mode;  // "wal"
  int synchronous = 0;       // 2 = FULL
  bool foreign_keys = false;
  int busy_timeout_ms = 0;
  int schema_version = 0;  // PRAGMA user_version
};

// A platform to create on first start, with its presets as behaviours.
struct SeedPlatform {
  std::string name;
  std::string description_json;
  std::string presets_json;
  std::vector<Preset> presets;
};

class StoreTransaction;  // storage/store_transaction.h

class Store {
 public:
  // Opens or creates the database at `path` (parent directories are created), sets the pragmas,
  // migrates the schema and recovers interrupted jobs. Refuses a file from a newer comot.
  static Result<std::unique_ptr<Store>> Open(const std::filesystem::path& path, StoreOptions options = {});

  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;

  Result<StorageSettings> Settings();

  // --- Platforms -------------------------------------------------------------------------------
  // ALREADY_EXISTS when a platform of that name exists.
  Result<PlatformRecord> CreatePlatform(PlatformRecord platform);
  Result<PlatformRecord> GetPlatform(std::string_view name);  // NOT_FOUND
  Result<std::vector<PlatformRecord>> ListPlatforms();        // by name

  // Creates each seed platform that does not exist yet, with its presets as behaviours (origin
  // "preset"; label from the preset's intent, "unlabelled" when it has none), all in one transaction.
  // Platforms that exist are left untouched, so calling it on every start is safe. Returns how many
  // platforms it created.
  Result<int> SeedPlatforms(const std::vector<SeedPlatform>& seeds);

  // --- Behaviours ------------------------------------------------------------------------------
  // NOT_FOUND for an unknown platform, ALREADY_EXISTS for a name the platform already has.
  Result<BehaviourRecord> AddBehaviour(BehaviourRecord behaviour);
  Result<BehaviourRecord> GetBehaviour(std::int64_t id);                      // NOT_FOUND
  // Gives an unlabelled behaviour its label ("random" or "collective"), once: a growth step stores
  // the behaviour it tunes unlabelled before the robots run it and labels it with the run's verdict.
  // NOT_FOUND for an unknown id, FAILED_PRECONDITION when it already has a label.
  Result<BehaviourRecord> LabelBehaviour(std::int64_t id, std::string_view label);
  Result<std::vector<BehaviourRecord>> ListBehaviours(std::string_view platform);  // by id
  // The platform's behaviours with telemetry windows and one of `labels`, by id: the robot data of a
  // library, found on the label index however many other behaviours (unlabelled recordings) the
  // platform has. INVALID_ARGUMENT for an empty list or an unknown label.
  Result<std::vector<BehaviourRecord>> ListBehavioursWithWindows(std::string_view platform,
                                                                 std::span<const std::string_view> labels);

  // --- Telemetry windows -----------------------------------------------------------------------
  // Stores a window, or acknowledges a retry: when (gateway id, sequence) is already stored with the
  // same content the result says newly_stored = false and nothing is written; with different content
  // it is ALREADY_EXISTS (a gateway reusing sequence numbers would otherwise lose data silently).
  Result<WindowAck> InsertWindow(const TelemetryWindow& window);
  // The same for a batch, in one transaction: any invalid or conflicting window stores none of them.
  Result<std::vector<WindowAck>> InsertWindows(const std::vector<TelemetryWindow>& windows);
  // A platform's windows (optionally of one behaviour), in the order they were stored.
  Result<std::vector<TelemetryWindow>> ListWindows(std::string_view platform,
                                                   std::optional<std::int64_t> behaviour_id = std::nullopt);
  Result<std::int64_t> CountWindows(std::string_view platform,
                                    std::optional<std::int64_t> behaviour_id = std::nullopt);
  // The highest sequence stored for a gateway, or none for a gateway never heard from, so a
  // reconnecting gateway knows which of its buffered windows it can drop.
  Result<std::optional<std::int64_t>> LastSequence(std::string_view gateway_id);

  // --- Library versions and the active pointer -------------------------------------------------
  // Stores a new immutable version numbered one past the platform's latest; returns that number.
  Result<int> AddLibraryVersion(LibraryVersionRecord version);
  // Adds a version and makes it active in one transaction: a failure leaves both the version list
  // and the active version as they were.
  Result<int> AddLibraryVersionAndActivate(LibraryVersionRecord version);
  Result<std::vector<LibraryVersionRecord>> ListLibraryVersions(std::string_view platform);  // oldest first
  Result<LibraryVersionRecord> GetLibraryVersion(std::string_view platform, int version);    // NOT_FOUND
  // Points the platform at one of its stored versions; older versions stay, so this is rollback.
  Status SetActiveVersion(std::string_view platform, int version);
  // None until a version has been activated; NOT_FOUND for an unknown platform.
  Result<std::optional<int>> ActiveVersion(std::string_view platform);

  // --- Growth history --------------------------------------------------------------------------
  // The entry's library version must exist on its platform.
  Result<GrowthRecord> AppendGrowth(GrowthRecord entry);
  Result<std::vector<GrowthRecord>> ListGrowth(std::string_view platform);  // in append order

  // --- Jobs ------------------------------------------------------------------------------------
  // A new job in state "queued" with progress 0; ALREADY_EXISTS when the caller's id is taken.
  Result<JobRecord> CreateJob(const JobSpec& spec);
  // FAILED_PRECONDITION for a job already in a final state (succeeded, failed, cancelled): a worker
  // reporting progress on a cancelled job learns that it should stop.
  Result<JobRecord> UpdateJob(std::string_view id, const JobUpdate& update);
  Result<JobRecord> GetJob(std::string_view id);  // NOT_FOUND
  // Every job, or those in one state, oldest first.
  Result<std::vector<JobRecord>> ListJobs(std::optional<std::string_view> state = std::nullopt);
  // Marks jobs left queued or running by a previous process interrupted, with kInterruptedJobMessage;
  // returns how many. Open calls it.
  Result<int> RecoverInterruptedJobs();

  // --- Artefacts -------------------------------------------------------------------------------
  // Stores the artefact, or keeps the stored one when its hash is the same; true when it changed.
  Result<bool> PutArtefact(ArtefactRecord artefact);
  Result<ArtefactRecord> GetArtefact(std::string_view name);  // NOT_FOUND

  // --- Several changes as one ------------------------------------------------------------------
  // Runs `body` in one transaction over StoreTransaction's operations, for changes that span the
  // calls above (a growth step stores a behaviour, its windows, a library version, a growth row and
  // the job's progress): when `body` returns OK everything it did is committed together; when it or
  // any write fails, nothing is. `body` must not call the Store itself (the store's mutex is held).
  Status Transact(const std::function<Status(StoreTransaction&)>& body);

 private:
  friend class StoreTransaction;

  Store(Database database, StoreOptions options) : database_(std::move(database)), options_(std::move(options)) {}

  std::int64_t Now() const { return options_.clock(); }

  // The *Locked helpers run with mutex_ held, inside whatever transaction the caller opened.
  Status RequirePlatformLocked(std::string_view name);
  Result<PlatformRecord> InsertPlatformLocked(PlatformRecord platform);
  Result<BehaviourRecord> InsertBehaviourLocked(BehaviourRecord behaviour);
  Result<BehaviourRecord> GetBehaviourLocked(std::int64_t id);
  Result<BehaviourRecord> LabelBehaviourLocked(std::int64_t id, std::string_view label);
  Result<std::optional<BehaviourRecord>> FindBehaviourByParamsLocked(std::string_view platform,
                                                                     const SwarmParams& params);
  Result<WindowAck> StoreWindowLocked(const TelemetryWindow& window);
  Result<int> InsertLibraryVersionLocked(LibraryVersionRecord version);
  Status ActivateLocked(std::string_view platform, int version);
  Result<int> InsertAndActivateLibraryVersionLocked(LibraryVersionRecord version);
  Result<GrowthRecord> AppendGrowthLocked(GrowthRecord entry);
  Result<JobRecord> UpdateJobLocked(std::string_view id, const JobUpdate& update);
  Result<JobRecord> GetJobLocked(std::string_view id);

  std::mutex mutex_;
  Database database_;
  StoreOptions options_;
};

}  // namespace comot
