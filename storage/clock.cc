#include "storage/clock.h"

#include <chrono>

namespace comot {

std::int64_t SystemUnixMillis() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace comot
