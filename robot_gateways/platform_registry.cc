#include "robot_gateways/platform_registry.h"

#include <algorithm>

#include "engine/boids/boid_swarm_platform.h"
#include "robot_gateways/sphero/sphero_swarm.h"
#ifdef COMOT_WITH_PIONEER
#include "robot_gateways/pioneer_sim/pioneer_swarm.h"
#endif

namespace comot {

const std::vector<RegisteredPlatform>& RegisteredPlatforms() {
  static const std::vector<RegisteredPlatform> platforms = {
      {"boids", {}, "200 point-mass boids in 1000 x 1000 (DESIGN 3.1)", true,
       [] { return std::make_unique<BoidSwarmPlatform>(); }},
#ifdef COMOT_WITH_PIONEER
      {"pioneer3dx", {"pioneer"}, "8 Pioneer 3-DX in Bullet, lab deployment (4 x 4 m start area, soft wall push)", true,
       [] { return std::make_unique<PioneerSwarm>(); }},
      {"pioneer3dx-spread", {"pioneer-spread"}, "8 Pioneer 3-DX in Bullet, spread over 20 x 20 m, hard sonar push", true,
       [] { return std::make_unique<PioneerSwarm>(PioneerSwarmOptions::Spread()); }},
#endif
      {"spherobolt-sim", {"sphero"}, "3 simulated Sphero BOLTs in 2 x 2 m (the BOLT's motion model)", true,
       [] { return std::make_unique<SpheroSwarm>(); }},
  };
  return platforms;
}

Result<const RegisteredPlatform*> FindPlatform(std::string_view name) {
  std::string known;
  for (const RegisteredPlatform& p : RegisteredPlatforms()) {
    if (p.name == name || std::find(p.aliases.begin(), p.aliases.end(), name) != p.aliases.end()) return &p;
    known += (known.empty() ? "" : ", ") + p.name;
  }
#ifndef COMOT_WITH_PIONEER
  known += " (this build has no Bullet gateways)";
#endif
  return Status::NotFound("unknown platform '" + std::string(name) + "' (known: " + known + ")");
}

}  // namespace comot
