// Named swarm configurations ("presets"), kept as data: data/presets.json lists, per platform, the
// values a preset leaves out (defaults) and the presets themselves. The paper's Tables 1–2 give only
// Wa, Wc, Ws, Ra, Rc, Rs, so the rest comes from the platform's documented defaults.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "engine/common/status.h"
#include "engine/platform/swarm_params.h"

namespace comot {

struct Preset {
  std::string platform;
  std::string name;
  std::string description;
  // "collective", "random" or "" — what the preset is meant to show (the paper's Table 2 / Table 1).
  std::string intent;
  SwarmParams params;
};

// Parses the presets document; every preset must end up with all 11 parameters finite.
Result<std::vector<Preset>> ParsePresets(std::string_view json_text);

// Finds a preset by platform and case-sensitive name.
const Preset* FindPreset(const std::vector<Preset>& presets, std::string_view platform,
                         std::string_view name);

// The presets of `platform` in the order of `presets`; with an `intent` ("collective" or "random"),
// only those meant to show it.
std::vector<Preset> PresetsOf(const std::vector<Preset>& presets, std::string_view platform,
                              std::string_view intent = "");

// Parses "Ws=0.1,Wa=0.5,..." over `base`: named parameters replace base values.
Result<SwarmParams> ParseParamAssignments(std::string_view text, SwarmParams base);
// The inverse: all 11 parameters as "Ws=0.2,Wa=0.5,..." (4 significant digits).
std::string FormatParamAssignments(const SwarmParams& params);

}  // namespace comot
