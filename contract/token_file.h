// A bearer token file as comotd and its clients both read it: the whole file, surrounding blanks
// (a trailing newline) ignored, so the one file a lab writes works on both sides.
#pragma once

#include <string>

#include "engine/common/status.h"

namespace comot::contract {

// INVALID_ARGUMENT "cannot read token file P" or "token file P is empty".
Result<std::string> ReadTokenFile(const std::string& path);

}  // namespace comot::contract
