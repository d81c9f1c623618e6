// LibraryCache: parsed transfer libraries by (platform, version), shared by concurrent Tune calls so a
// library's JSON is parsed once rather than per request. Versions are immutable, so an entry can
// never go stale and the cache needs no invalidation.
//
// It is bounded, least recently used out first: growth and imports add versions for as long as the
// server runs, and each parsed library is a few hundred kilobytes, while tuning traffic touches few
// of them — each platform's active version and perhaps a rollback target. An evicted version is
// simply read and parsed again when next asked for; callers still holding it keep it alive.
//
// Thread-safe. Two threads missing the same entry may both parse it; one result is kept.
#pragma once

#include <cstddef>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <utility>

#include "engine/common/status.h"
#include "engine/transfer/transfer_library.h"
#include "storage/store.h"

namespace comot {

class LibraryCache {
 public:
  // Room for the active and a rollback version of a few platforms.
  static constexpr size_t kDefaultCapacity = 8;

  // Keeps at most `capacity` libraries (0 keeps none: every Get reads the store).
  explicit LibraryCache(Store& store, size_t capacity = kDefaultCapacity) : store_(store), capacity_(capacity) {}

  // NOT_FOUND for an unknown platform or version.
  Result<std::shared_ptr<const TransferLibrary>> Get(std::string_view platform, int version);

 private:
  using Key = std::pair<std::string, int>;
  using Entry = std::pair<Key, std::shared_ptr<const TransferLibrary>>;

  // The cached library, now the most recently used, or null. Needs mutex_.
  std::shared_ptr<const TransferLibrary> FindLocked(const Key& key);

  Store& store_;
  const size_t capacity_;
  std::mutex mutex_;
  std::list<Entry> recency_;                           // most recently used first
  std::map<Key, std::list<Entry>::iterator> entries_;  // into recency_
};

}  // namespace comot
