// The store's notion of "now", as unix milliseconds. It is injectable so tests can pin timestamps
// (e.g. to check that a job's updated_at moves while created_at does not) without sleeping.
#pragma once

#include <cstdint>
#include <functional>

namespace comot {

using UnixMillisClock = std::function<std::int64_t()>;

// The system clock.
std::int64_t SystemUnixMillis();

}  // namespace comot
