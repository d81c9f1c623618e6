#include "clients/comotctl/platforms.h"

#include "clients/comotctl/cli_support.h"
#include "robot_gateways/platform_registry.h"

namespace comot::cli {

const std::vector<std::string>& PlatformNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const RegisteredPlatform& p : RegisteredPlatforms()) out.push_back(p.aliases.empty() ? p.name : p.aliases.front());
    return out;
  }();
  return names;
}

bool KnownPlatform(const std::string& name) { return FindPlatform(name).ok(); }

std::unique_ptr<SwarmPlatform> MakePlatform(const std::string& name) {
  Result<const RegisteredPlatform*> found = FindPlatform(name);
  if (!found.ok()) throw CommandError(found.status().message(), 2);
  return (*found)->make();
}

std::vector<Preset> PlatformPresets(const PlatformDescription& platform, const std::string& intent) {
  return PresetsOf(BundledPresets(), platform.name, intent);
}

}  // namespace comot::cli
