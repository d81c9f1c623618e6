// Swarm configurations for tests, written the way a user types them on the command line.
#pragma once

#include <string_view>

#include <gtest/gtest.h>

#include "engine/platform/presets.h"

namespace comot::testing {

// "Ws=0.2,Wa=0.6,..." over all-zero parameters; a typo fails the test that uses it.
inline SwarmParams Params(std::string_view assignments) {
  Result<SwarmParams> params = ParseParamAssignments(assignments, SwarmParams{});
  EXPECT_TRUE(params.ok()) << params.status().message();
  return params.ok() ? *params : SwarmParams{};
}

// A polarised school that forms within a few hundred ticks (the bundled "school" preset).
inline SwarmParams School() {
  return Params("Ws=0.2,Wa=1.0,Wc=0.1,Vmax=4,Vmin=2,Rs=15,Rc=300,Ra=300,Ps=1,Pc=1,Pa=1");
}

}  // namespace comot::testing
