// Boid simulator throughput in agent-ticks per second on one core, at constant density
// (N = 200 in 1000 × 1000, Rs = 25, Ra = Rc = 100) for N = 200, 1 000, 5 000, in two regimes:
// "spread" (alignment and separation, no cohesion: density stays near uniform) and "flocking"
// (with cohesion: agents gather, every agent has tens to hundreds of neighbours).
#include <cmath>

#include <benchmark/benchmark.h>

#include "engine/boids/boid_simulator.h"
#include "engine/platform/presets.h"

namespace comot {
namespace {

SwarmParams BenchParams(double cohesion) {
  SwarmParams p =
      *ParseParamAssignments("Ws=0.5,Wa=0.5,Vmax=4,Vmin=1,Rs=25,Rc=100,Ra=100,Ps=1,Pc=1,Pa=1", {});
  p[Param::kWc] = cohesion;
  return p;
}

void RunBoids(benchmark::State& state, double cohesion) {
  const int n = static_cast<int>(state.range(0));
  const double side = 1000.0 * std::sqrt(n / 200.0);
  BoidSimulator sim({n, side, side}, BenchParams(cohesion), 1);
  for (int t = 0; t < 500; ++t) sim.Step();  // past the random start into the regime
  std::vector<double> features;
  for (auto _ : state) {
    sim.Step(&features);
    benchmark::DoNotOptimize(features.data());
  }
  state.SetItemsProcessed(state.iterations() * n);
  double neighbours = 0;
  for (int i = 0; i < n; ++i) neighbours += features[static_cast<size_t>(i) * kRawFeatureCount + kNAC];
  state.counters["mean_nAC"] = neighbours / n;
}

void BM_BoidsSpread(benchmark::State& state) { RunBoids(state, 0.0); }
void BM_BoidsFlocking(benchmark::State& state) { RunBoids(state, 0.1); }

BENCHMARK(BM_BoidsSpread)->Arg(200)->Arg(1000)->Arg(5000);
BENCHMARK(BM_BoidsFlocking)->Arg(200)->Arg(1000)->Arg(5000);

}  // namespace
}  // namespace comot

BENCHMARK_MAIN();
