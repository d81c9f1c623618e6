// Running configurations on a platform simulation the way the experiments (and comotctl) do: every
// run from a fresh placement, seeded by the run's number, so a stream of runs is reproducible and
// its runs independent.
#pragma once

#include <cstdint>
#include <memory>

#include "engine/platform/swarm_platform.h"

namespace comot::experiments {

// Independent random streams of one seed: the `index`-th seed of stream `stream` (an experiment's
// own enumeration of its streams), so adding a stream or a run never shifts another's.
uint64_t StreamSeed(uint64_t seed, uint64_t stream, uint64_t index = 0);

// Control ticks in `seconds` of platform time (a boid tick is one step); at least one.
int TicksFor(const PlatformDescription& platform, double seconds);

// Run n of the stream places the robots by the n-th seed derived from `seed`; configurations out of
// the platform's bounds are refused.
RunOnPlatform FreshPlacements(std::shared_ptr<SwarmPlatform> platform, uint64_t seed);

}  // namespace comot::experiments
