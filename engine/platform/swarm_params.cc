#include "engine/platform/swarm_params.h"

#include <cctype>

namespace comot {

std::optional<Param> ParamFromName(std::string_view name) {
  for (int i = 0; i < kParamCount; ++i) {
    const std::string_view candidate = kParamNames[i];
    if (candidate.size() != name.size()) continue;
    bool same = true;
    for (size_t c = 0; c < name.size() && same; ++c) {
      same = std::tolower(static_cast<unsigned char>(candidate[c])) ==
             std::tolower(static_cast<unsigned char>(name[c]));
    }
    if (same) return static_cast<Param>(i);
  }
  return std::nullopt;
}

}  // namespace comot
