// The platform simulations comotctl drives, by name (robot_gateways/platform_registry.h: the same
// list comot-gateway serves), and their presets.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "engine/platform/presets.h"
#include "engine/platform/swarm_platform.h"

namespace comot::cli {

// Each registered platform by the short name the experiments' reports use: boids, pioneer and
// pioneer-spread (when built with the Bullet gateways: the lab deployment and the earlier spread
// one, PioneerSwarmOptions) and sphero.
const std::vector<std::string>& PlatformNames();
// Short names and the registry's own (pioneer3dx, spherobolt-sim, ...).
bool KnownPlatform(const std::string& name);
// Throws CommandError (exit 2) naming the known platforms for an unknown name.
std::unique_ptr<SwarmPlatform> MakePlatform(const std::string& name);

// The bundled presets of a platform whose intent is `intent` ("" for all), ordered by name (the JSON
// parser sorts keys).
std::vector<Preset> PlatformPresets(const PlatformDescription& platform, const std::string& intent = "");

}  // namespace comot::cli
