// Field checks shared by the Store's write paths. Each returns INVALID_ARGUMENT naming the field and
// what was wrong with it, so a rejected request can be reported to a user as is. The schema repeats
// the essential rules as CHECK constraints; these run first so the messages are precise.
#pragma once

#include <span>
#include <string_view>

#include "engine/common/status.h"
#include "engine/platform/swarm_params.h"

namespace comot {

// A platform name in a store request, by the engine's one rule for them (ValidatePlatformName(field,
// name) in engine/platform/platform_description.h); the message calls it the "platform name".
Status ValidatePlatformName(std::string_view name);

// 1–128 printable ASCII characters without spaces (gateway ids, job ids).
Status ValidateIdentifier(std::string_view field, std::string_view value);

// Non-empty, at most 256 bytes, no control characters (behaviour names, artefact names, hashes).
Status ValidateName(std::string_view field, std::string_view value);

Status ValidateOneOf(std::string_view field, std::string_view value, std::span<const std::string_view> allowed);

// All 11 parameters finite; the message names the first that is not.
Status ValidateFiniteParams(const SwarmParams& params);

}  // namespace comot
