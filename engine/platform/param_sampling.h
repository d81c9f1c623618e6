// Random swarm configurations within a platform's bounds: the starts of tuning episodes and the
// configurations of the labelled data set.
#pragma once

#include "engine/common/rng.h"
#include "engine/platform/platform_description.h"

namespace comot {

// Every parameter uniform within its bounds, then Vmin uniform in [min, Vmax].
SwarmParams SampleUniform(const PlatformDescription& platform, Rng& rng);

// A prior biased towards structured motion (DESIGN §3.1), expressed as fractions of each range so it
// applies to any platform: strong alignment (Wa ≥ 30 %), some cohesion (Wc ≥ 5 %), weak separation
// (Ws ≤ 30 %), wide cohesion and alignment radii (≥ 27 %), likely cohesion and alignment (Pc, Pa ≥ 50 %).
// On boid bounds that is Wa ∈ [0.3, 1], Wc ∈ [0.01, 0.2], Ws ∈ [0, 0.3], Rc, Ra ∈ [150, 500].
SwarmParams SampleStructuredBiased(const PlatformDescription& platform, Rng& rng);

}  // namespace comot
