#include "experiments/simulation.h"

#include <algorithm>
#include <cmath>

#include "engine/common/rng.h"

namespace comot::experiments {

uint64_t StreamSeed(uint64_t seed, uint64_t stream, uint64_t index) {
  return Rng::Derive(Rng::Derive(seed, stream).Next(), index).Next();
}

int TicksFor(const PlatformDescription& platform, double seconds) {
  const double tick = platform.tick_seconds > 0 ? platform.tick_seconds : 1.0;
  return std::max(1, static_cast<int>(std::lround(seconds / tick)));
}

RunOnPlatform FreshPlacements(std::shared_ptr<SwarmPlatform> platform, uint64_t seed) {
  auto runs = std::make_shared<uint64_t>(0);
  return [platform = std::move(platform), runs, seed](const SwarmParams& params, int ticks) -> Result<Trajectory> {
    COMOT_RETURN_IF_ERROR(Validate(platform->description(), params));
    platform->Reset(Rng::Derive(seed, (*runs)++).Next());
    return platform->Run(params, ticks);
  };
}

}  // namespace comot::experiments
