#include "clients/comotctl/platforms.h"

#include "clients/comotctl/cli_support.h"
#include "engine/boids/boid_swarm_platform.h"
#include "robot_gateways/sphero/sphero_swarm.h"
#ifdef COMOT_WITH_PIONEER
#include "robot_gateways/pioneer_sim/pioneer_swarm.h"
#endif

namespace comot::cli {

const std::vector<std::string>& PlatformNames() {
#ifdef COMOT_WITH_PIONEER
  static const std::vector<std::string> names = {"boids", "pioneer", "pioneer-spread", "sphero"};
#else
  static const std::vector<std::string> names = {"boids", "sphero"};
#endif
  return names;
}

std::unique_ptr<SwarmPlatform> MakePlatform(const std::string& name) {
  if (name == "boids") return std::make_unique<BoidSwarmPlatform>();
  if (name == "sphero" || name == "spherobolt") return std::make_unique<SpheroSwarm>();
#ifdef COMOT_WITH_PIONEER
  if (name == "pioneer" || name == "pioneer3dx") return std::make_unique<PioneerSwarm>();
  if (name == "pioneer-spread") return std::make_unique<PioneerSwarm>(PioneerSwarmOptions::Spread());
  throw CommandError("unknown platform '" + name + "' (known: boids, pioneer, pioneer-spread, sphero)", 2);
#else
  throw CommandError("unknown platform '" + name + "' (known: boids, sphero; this build has no Bullet gateways)", 2);
#endif
}

std::vector<Preset> PlatformPresets(const PlatformDescription& platform, const std::string& intent) {
  return PresetsOf(BundledPresets(), platform.name, intent);
}

}  // namespace comot::cli
