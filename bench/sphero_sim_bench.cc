// Simulated Sphero BOLT swarm speed: three robots, the lab controller every 0.25 s, model integrated
// every 0.05 s. Reports the real-time factor (simulated seconds per wall second) on one core.
#include <benchmark/benchmark.h>

#include "data/bundled_data.h"
#include "engine/platform/presets.h"
#include "robot_gateways/sphero/sphero_swarm.h"

namespace comot {
namespace {

void BM_SpheroSwarmMinute(benchmark::State& state) {
  const std::vector<Preset> presets = std::move(ParsePresets(embedded::PresetsJson())).value();
  const SwarmParams params = FindPreset(presets, "spherobolt", "SC1")->params;
  SpheroSwarm swarm;
  swarm.Reset(1);
  for (auto _ : state) benchmark::DoNotOptimize(swarm.Run(params, 240));  // 60 s
  state.counters["real_time_factor"] =
      benchmark::Counter(60.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SpheroSwarmMinute)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace comot

BENCHMARK_MAIN();
