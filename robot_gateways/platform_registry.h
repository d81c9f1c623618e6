// The swarms this build can drive, by name: the one list comot-gateway, comotctl and the
// experiments choose from. Simulations sit behind the same SwarmPlatform interface a real swarm
// does (engine/platform/swarm_platform.h); the Bullet ones exist only in builds with
// COMOT_BUILD_GATEWAYS.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/status.h"
#include "engine/platform/swarm_platform.h"

namespace comot {

struct RegisteredPlatform {
  std::string name;                  // what --platform takes
  std::vector<std::string> aliases;  // older or shorter names that mean the same swarm
  std::string description;           // one line for --help
  bool simulated = true;             // may run faster than real time
  std::function<std::unique_ptr<SwarmPlatform>()> make;
};

const std::vector<RegisteredPlatform>& RegisteredPlatforms();

// NOT_FOUND naming the known platforms when neither a name nor an alias matches.
Result<const RegisteredPlatform*> FindPlatform(std::string_view name);

}  // namespace comot
