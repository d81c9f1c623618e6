#include "server/core/library_cache.h"

namespace comot {

Result<std::shared_ptr<const TransferLibrary>> LibraryCache::Get(std::string_view platform, int version) {
  Key key{std::string(platform), version};
  {
    std::lock_guard lock(mutex_);
    if (std::shared_ptr<const TransferLibrary> cached = FindLocked(key)) return cached;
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
  if (std::shared_ptr<const TransferLibrary> cached = FindLocked(key)) return cached;  // parsed meanwhile
  recency_.emplace_front(key, parsed);
  entries_.emplace(std::move(key), recency_.begin());
  while (recency_.size() > capacity_) {
    entries_.erase(recency_.back().first);
    recency_.pop_back();
  }
  return parsed;
}

std::shared_ptr<const TransferLibrary> LibraryCache::FindLocked(const Key& key) {
  auto it = entries_.find(key);
  if (it == entries_.end()) return nullptr;
  recency_.splice(recency_.begin(), recency_, it->second);
  return it->second->second;
}

}  // namespace comot
