#include "server/core/library_cache.h"

namespace comot {

Result<std::shared_ptr<const TransferLibrary>> LibraryCache::Get(std::string_view platform, int version) {
  std::pair<std::string, int> key{std::string(platform), version};
  {
    std::lock_guard lock(mutex_);
    if (auto it = libraries_.find(key); it != libraries_.end()) return it->second;
  }
  // Read and parse outside the lock so a slow parse does not hold up tunes of cached versions.
  Result<LibraryVersionRecord> record = store_.GetLibraryVersion(platform, version);
  if (!record.ok()) return record.status();
  Result<TransferLibrary> library = TransferLibrary::FromJson(record->library_json);
  if (!library.ok()) {
    return Status::Internal("stored library " + key.first + " v" + std::to_string(version) + ": " +
                            library.status().message());
  }
  auto parsed = std::make_shared<const TransferLibrary>(std::move(*library));
  std::lock_guard lock(mutex_);
  return libraries_.try_emplace(std::move(key), std::move(parsed)).first->second;
}

}  // namespace comot
