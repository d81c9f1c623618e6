// The load scenario's figures as a table, each beside its target (issue 16), and the verdict on the
// hard ones: correctness — no stream refused, every acknowledged window stored exactly once, comotd
// stopping cleanly at the end — fails a run; latency and memory are measured and judged, never
// fatal, since they depend on what else the machine runs.
#pragma once

#include <cstdio>

#include "tests/reliability/harness/load_scenario.h"

namespace comot::reliability {

inline constexpr double kTuneP99TargetMs = 150.0;
inline constexpr double kHealthzTargetMs = 50.0;

bool HardTargetsMet(const LoadResults& results);

void PrintLoadReport(const LoadOptions& options, const LoadResults& results, std::FILE* out);

}  // namespace comot::reliability
