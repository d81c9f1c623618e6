#include "engine/platform/param_sampling.h"

#include <algorithm>
#include <array>

namespace comot {
namespace {

struct UnitRange {
  double lo = 0.0;
  double hi = 1.0;
};

SwarmParams SampleWithin(const PlatformDescription& platform, Rng& rng,
                         const std::array<UnitRange, kParamCount>& unit_ranges) {
  SwarmParams params;
  for (int i = 0; i < kParamCount; ++i) {
    const ParamBounds& b = platform.bounds[i];
    params.values[i] = b.min + b.span() * rng.Uniform(unit_ranges[i].lo, unit_ranges[i].hi);
  }
  // Vmin is drawn below the drawn Vmax rather than clamped, so it does not pile up at Vmax.
  const double vmin_lo = platform.bound(Param::kVmin).min;
  params[Param::kVmin] = rng.Uniform(vmin_lo, std::max(vmin_lo, params[Param::kVmax]));
  return params;
}

}  // namespace

SwarmParams SampleUniform(const PlatformDescription& platform, Rng& rng) {
  std::array<UnitRange, kParamCount> whole;
  whole.fill({0.0, 1.0});
  return SampleWithin(platform, rng, whole);
}

SwarmParams SampleStructuredBiased(const PlatformDescription& platform, Rng& rng) {
  std::array<UnitRange, kParamCount> biased;
  biased.fill({0.0, 1.0});
  biased[static_cast<int>(Param::kWs)] = {0.0, 0.3};
  biased[static_cast<int>(Param::kWa)] = {0.3, 1.0};
  biased[static_cast<int>(Param::kWc)] = {0.05, 1.0};
  biased[static_cast<int>(Param::kRc)] = {0.27, 1.0};
  biased[static_cast<int>(Param::kRa)] = {0.27, 1.0};
  biased[static_cast<int>(Param::kPc)] = {0.5, 1.0};
  biased[static_cast<int>(Param::kPa)] = {0.5, 1.0};
  return SampleWithin(platform, rng, biased);
}

}  // namespace comot
