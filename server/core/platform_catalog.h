// PlatformCatalog: the platforms the server knows, their behaviours, and how much data each has —
// the LibraryService's platform calls. Descriptions are immutable once created, so the catalog keeps
// each parsed description after its first use and every other part of the core asks it rather than
// parsing stored JSON per request.
//
// First start seeds the robot platforms of data/platforms.json (pioneer3dx, spherobolt) with the
// paper's presets as behaviours; later starts leave existing platforms untouched.
#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/status.h"
#include "engine/platform/platform_description.h"
#include "server/core/server_artefacts.h"
#include "storage/store.h"

namespace comot {

struct PlatformInfo {
  PlatformDescription description;
  std::optional<int> active_version;  // none until a library has been activated
  BehaviourCounts behaviours;
  std::int64_t window_count = 0;
  std::int64_t created_at_ms = 0;
};

class PlatformCatalog {
 public:
  PlatformCatalog(Store& store, const ServerArtefacts& artefacts) : store_(store), artefacts_(artefacts) {}

  // Creates the bundled robot platforms that do not exist yet; returns how many it created.
  Result<int> SeedBundledPlatforms();

  // INVALID_ARGUMENT names a bad field (engine/platform/platform_json.h), and a platform must have a
  // positive tick and at most kMaxWindowRobots agents (it could never send a window otherwise);
  // ALREADY_EXISTS when the name is taken.
  Result<PlatformInfo> CreatePlatform(const PlatformDescription& description);
  Result<std::vector<PlatformInfo>> ListPlatforms();                             // by name
  Result<PlatformInfo> GetPlatform(std::string_view name);                       // NOT_FOUND
  Result<std::vector<BehaviourRecord>> ListBehaviours(std::string_view platform);  // by id

  // The platform's description; NOT_FOUND for an unknown platform.
  Result<PlatformDescription> Description(std::string_view name);

 private:
  Result<PlatformInfo> InfoOf(const PlatformRecord& record);

  Store& store_;
  const ServerArtefacts& artefacts_;
  std::mutex mutex_;
  std::map<std::string, PlatformDescription, std::less<>> descriptions_;
};

}  // namespace comot
