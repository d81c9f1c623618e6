// Paging of list calls (ListBehaviours, ListLibraryVersions, ListJobs): page_size 1–1000, 100 when
// 0; the page token is the key of the last item of the previous page, so a page continues after
// that item even when newer items have been added at the front of a newest-first list meanwhile.
// Tokens are opaque to clients.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/status.h"

namespace comot::server {

inline constexpr std::uint32_t kDefaultPageSize = 100;
inline constexpr std::uint32_t kMaxPageSize = 1000;

// The page of `items` (in list order) after the item whose `key(item)` is `page_token` (from the
// start when empty); sets `next_page_token` ("" on the last page). INVALID_ARGUMENT for a page size
// above the limit or a token this list never issued.
template <typename T, typename Key>
Result<std::span<const T>> Page(const std::vector<T>& items, std::uint32_t page_size, std::string_view page_token,
                                Key&& key, std::string* next_page_token) {
  if (page_size > kMaxPageSize) {
    return Status::InvalidArgument("page_size must be within [1, " + std::to_string(kMaxPageSize) + "], got " +
                                   std::to_string(page_size));
  }
  const size_t size = page_size == 0 ? kDefaultPageSize : page_size;
  size_t start = 0;
  if (!page_token.empty()) {
    while (start < items.size() && key(items[start]) != page_token) ++start;
    if (start == items.size()) return Status::InvalidArgument("page_token is not one this list issued");
    ++start;
  }
  const size_t end = std::min(items.size(), start + size);
  *next_page_token = end < items.size() ? key(items[end - 1]) : "";
  return std::span<const T>(items.data() + start, end - start);
}

}  // namespace comot::server
