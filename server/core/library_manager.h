// LibraryManager: a platform's transfer libraries as immutable, numbered versions with one active
// version — the LibraryService's library calls. TF Serving's model versions are the model: a build
// never changes a stored version, "rollback" only moves the active pointer, and export/import move a
// version between servers as its exact JSON.
//
// A rebuild reads every labelled behaviour with telemetry (server/core/stored_robot_data.h), builds the
// library against the server's boid source statistics and stores it — with its activation, when asked
// — in one transaction, so a failure anywhere leaves the previous active version serving.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/status.h"
#include "engine/transfer/transfer_library.h"
#include "server/core/core_observer.h"
#include "server/core/library_cache.h"
#include "server/core/platform_catalog.h"
#include "server/core/server_artefacts.h"
#include "storage/store.h"

namespace comot {

struct LibraryVersionInfo {
  LibraryVersionRecord record;
  bool active = false;
};

struct LibraryVersionDetail {
  LibraryVersionInfo info;
  std::shared_ptr<const TransferLibrary> library;  // parsed, shared with the tuning cache
};

struct ActivationChange {
  LibraryVersionInfo active;
  std::optional<int> previous_version;  // none when no version was active
};

struct ExportedLibrary {
  std::string platform;
  int version = 0;
  std::string library_json;  // TransferLibrary::ToJson, what ImportLibrary takes
};

class LibraryManager {
 public:
  LibraryManager(Store& store, const ServerArtefacts& artefacts, PlatformCatalog& platforms, LibraryCache& cache,
                 CoreObserver& observer)
      : store_(store), artefacts_(artefacts), platforms_(platforms), cache_(cache), observer_(observer) {}

  // A new version (origin "rebuild") from the stored data. FAILED_PRECONDITION when no behaviour
  // labelled random or collective has telemetry; INVALID_ARGUMENT for options whose view the
  // knowledge base cannot read.
  Result<LibraryVersionInfo> RebuildLibrary(std::string_view platform, const LibraryOptions& options, bool activate);

  Result<std::vector<LibraryVersionInfo>> ListLibraryVersions(std::string_view platform);  // oldest first
  // The given version, or the active one; NOT_FOUND when there is none.
  Result<LibraryVersionDetail> GetLibraryVersion(std::string_view platform, std::optional<int> version);
  // Makes a stored version active (rollback or roll forward).
  Result<ActivationChange> SetActiveVersion(std::string_view platform, int version);

  // The given version, or the active one, as its exact JSON.
  Result<ExportedLibrary> ExportLibrary(std::string_view platform, std::optional<int> version);
  // Stores an exported library as a new version (origin "import"). INVALID_ARGUMENT for a malformed
  // document or one of another platform; FAILED_PRECONDITION when it does not fit this server
  // (server/core/library_versions.h). A rejected import stores nothing.
  Result<LibraryVersionInfo> ImportLibrary(std::string_view platform, std::string_view library_json, bool activate);

  Result<std::vector<GrowthRecord>> GrowthHistory(std::string_view platform);  // append order

 private:
  Result<LibraryVersionInfo> AddVersion(LibraryVersionRecord record, bool activate);
  Result<int> VersionOrActive(std::string_view platform, std::optional<int> version);

  Store& store_;
  const ServerArtefacts& artefacts_;
  PlatformCatalog& platforms_;
  LibraryCache& cache_;
  CoreObserver& observer_;
};

}  // namespace comot
