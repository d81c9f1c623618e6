// The platform simulations comotctl drives, by name, and how a command runs configurations on them.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/platform/presets.h"
#include "engine/platform/swarm_platform.h"

namespace comot::cli {

// boids, pioneer and pioneer-spread (when built with the Bullet gateways: the lab deployment and the
// earlier spread one, PioneerSwarmOptions) and sphero.
const std::vector<std::string>& PlatformNames();
// Accepts the short names above and the platforms' own (pioneer3dx, spherobolt).
std::unique_ptr<SwarmPlatform> MakePlatform(const std::string& name);

// The bundled presets of a platform whose intent is `intent` ("" for all), ordered by name (the JSON
// parser sorts keys).
std::vector<Preset> PlatformPresets(const PlatformDescription& platform, const std::string& intent = "");

}  // namespace comot::cli
