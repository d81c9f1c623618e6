// PlatformDescription as JSON: how a platform crosses process boundaries and sits in files
// (data/platforms.json) and the store. One format everywhere, so a description written by one part
// reads back identically in another (doubles round-trip exactly):
//
//   {"name": "spherobolt", "agent_count": 3, "arena": {"width": 200, "height": 200},
//    "tick_seconds": 0.25, "units": {"length": "cm", "speed": "sphero speed unit (0-255)"},
//    "bounds": {"Ws": {"min": 0, "max": 2}, ..., "Pa": {"min": 0, "max": 1}},
//    "physics": {"body_length": 7.3, "speed_unit_per_second": 0.88, "max_deceleration": 133},
//    "collective": {"link_length": 60, "min_group_share": 1, "min_polarisation": 0.8,
//                   "min_spacing_bodies": 1.5, "min_speed": 35, "contact_distance": 8.5,
//                   "transient_seconds": 10, "min_window_share": 0.5}}
//
// "physics" and "collective" (platform_description.h) are optional, each all or nothing: a platform
// without them has no ground truth (engine/recognition/ground_truth.h).
//
// Bounds are keyed by parameter name (case-insensitive on input, kParamNames on output) so a file
// cannot silently shift a bound to the wrong parameter. Every rejection names the offending field.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/status.h"
#include "engine/platform/platform_description.h"

namespace comot {

// Rejects a description that cannot describe a platform, naming the first bad field: a name
// ValidatePlatformName rejects, agent_count < 1, a non-positive or non-finite arena, a negative or
// non-finite tick, empty units, bounds that are non-finite or have min > max, negative physics, and
// collective criteria without a body length or with shares outside [0, 1].
Status ValidatePlatformDescription(const PlatformDescription& platform);

// The JSON object above, bounds in the paper's parameter order.
nlohmann::ordered_json PlatformToJson(const PlatformDescription& platform);
std::string PlatformToJsonText(const PlatformDescription& platform);

// Parses and validates one description; every field but "physics" and "collective" is required.
Result<PlatformDescription> PlatformFromJson(const nlohmann::json& value);
Result<PlatformDescription> PlatformFromJsonText(std::string_view text);

// Parses {"platforms": [description, ...]} (data/platforms.json); names must be unique.
Result<std::vector<PlatformDescription>> ParsePlatforms(std::string_view text);

// {"Ws": …, …, "Pa": …} in the paper's order, for results and history records.
nlohmann::ordered_json SwarmParamsToJson(const SwarmParams& params);

}  // namespace comot
