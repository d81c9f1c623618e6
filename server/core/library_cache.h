// LibraryCache: parsed transfer libraries by (platform, version), shared by concurrent Tune calls so a
// library's JSON is parsed once rather than per request. Versions are immutable, so an entry can
// never go stale and the cache needs no invalidation; it holds the versions that were actually read
// (typically the active one and a rollback target), each a few hundred kilobytes.
//
// Thread-safe. Two threads missing the same entry may both parse it; one result is kept.
#pragma once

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
  explicit LibraryCache(Store& store) : store_(store) {}

  // NOT_FOUND for an unknown platform or version.
  Result<std::shared_ptr<const TransferLibrary>> Get(std::string_view platform, int version);

 private:
  Store& store_;
  std::mutex mutex_;
  std::map<std::pair<std::string, int>, std::shared_ptr<const TransferLibrary>> libraries_;
};

}  // namespace comot
