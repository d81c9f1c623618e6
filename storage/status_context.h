// Prefixes a Status's message with where it happened ("window 3 (gateway g1, sequence 7): …") while
// keeping its code, so a batch or seeding error still maps to the right gRPC / HTTP status.
#pragma once

#include <string_view>

#include "engine/common/status.h"

namespace comot {

Status WithContext(std::string_view context, const Status& status);

}  // namespace comot
