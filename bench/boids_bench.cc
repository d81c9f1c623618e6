// Boid simulator throughput in agent-ticks per second on one core, at constant density
// (N = 200 in 1000 × 1000, Rs = 25, Ra = Rc = 100) for N = 200, 1 000, 5 000, in two regimes:
// "spread" (alignment and separation, no cohesion: density stays near uniform) and "flocking"
// (with cohesion: agents gather, every agent has tens to hundreds of neighbours).
//
// Absolute rates differ 2–3x between machines of the same kind, so each run also reports `vs_naive`:
// its tick rate over that of a naive O(N²) tick of the same swarm, timed in the same process. Both do
// the same neighbour arithmetic on the same swarm on the same core, so a faster or slower machine
// moves them together: the ratio is what the neighbour grid and its vector lanes buy, and varies far
// less between machines than the rate itself.
#include <algorithm>
#include <cmath>
#include <ctime>
#include <map>
#include <utility>

#include <benchmark/benchmark.h>

#include "engine/boids/boid_rule.h"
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

// The reference tick: the Boid Guidance Algorithm as BoidSimulator::Step runs it (the 12 features of
// every agent from the frame the tick started from, then DesiredVelocity, p ← p + v, walls reflect),
// but each agent scans all N agents with plain scalar code instead of the grid's candidate ranges.
// It sums neighbours in another order, so it is not bit-identical to the simulator; it does the same
// neighbour work per agent and the same update, which is all a timing reference needs.
void NaiveStep(SwarmFrame& frame, const BoidArena& arena, const SwarmParams& params, Rng& rng,
               std::vector<double>& features) {
  const size_t n = frame.size();
  features.resize(n * kRawFeatureCount);
  const double rs2 = params[Param::kRs] * params[Param::kRs];
  const double rc2 = params[Param::kRc] * params[Param::kRc];
  const double ra2 = params[Param::kRa] * params[Param::kRa];
  const double rac2 = std::max(rc2, ra2);
  for (size_t i = 0; i < n; ++i) {
    NeighbourSums sums;
    for (size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dx = frame.x[j] - frame.x[i];
      const double dy = frame.y[j] - frame.y[i];
      const double d2 = dx * dx + dy * dy;
      if (d2 <= rac2) sums.nac += 1;
      if (d2 <= ra2) {
        sums.na += 1;
        sums.ax += frame.vx[j];
        sums.ay += frame.vy[j];
      }
      if (d2 <= rc2) {
        sums.nc += 1;
        sums.cx += dx;
        sums.cy += dy;
      }
      if (d2 <= rs2) {
        sums.ns += 1;
        sums.sx += dx;
        sums.sy += dy;
      }
    }
    WriteFeatureRow(sums, frame.x[i], frame.y[i], frame.vx[i], frame.vy[i], features.data() + i * kRawFeatureCount);
  }
  for (size_t i = 0; i < n; ++i) {
    Velocity v = DesiredVelocity(features.data() + i * kRawFeatureCount, params, rng);
    double px = frame.x[i] + v.x;
    double py = frame.y[i] + v.y;
    ReflectOffWall(arena.width, px, v.x);
    ReflectOffWall(arena.height, py, v.y);
    frame.x[i] = px;
    frame.y[i] = py;
    frame.vx[i] = v.x;
    frame.vy[i] = v.y;
  }
}

double CpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

// CPU seconds of one naive tick continuing `frame` (at least 3 ticks and 0.2 s). Google Benchmark
// calls a benchmark several times while it sizes the run, so each configuration is timed once.
double NaiveSecondsPerTick(const SwarmFrame& start, const BoidArena& arena, const SwarmParams& params,
                           double cohesion) {
  static std::map<std::pair<int, double>, double> timed;
  const auto key = std::pair(arena.agents, cohesion);
  if (auto it = timed.find(key); it != timed.end()) return it->second;
  SwarmFrame frame = start;
  Rng rng(1);
  std::vector<double> features;
  int ticks = 0;
  const double t0 = CpuSeconds();
  while (ticks < 3 || CpuSeconds() - t0 < 0.2) {
    NaiveStep(frame, arena, params, rng, features);
    benchmark::DoNotOptimize(features.data());
    ++ticks;
  }
  return timed[key] = (CpuSeconds() - t0) / ticks;
}

void RunBoids(benchmark::State& state, double cohesion) {
  const int n = static_cast<int>(state.range(0));
  const double side = 1000.0 * std::sqrt(n / 200.0);
  const BoidArena arena{n, side, side};
  BoidSimulator sim(arena, BenchParams(cohesion), 1);
  for (int t = 0; t < 500; ++t) sim.Step();  // past the random start into the regime
  // The naive reference continues the same warmed-up swarm, so it sees the regime's neighbourhoods.
  const double naive_seconds_per_tick = NaiveSecondsPerTick(sim.frame(), arena, sim.params(), cohesion);
  std::vector<double> features;
  const double t0 = CpuSeconds();  // CPU time, like Google Benchmark's items_per_second
  for (auto _ : state) {
    sim.Step(&features);
    benchmark::DoNotOptimize(features.data());
  }
  const double grid_seconds_per_tick = (CpuSeconds() - t0) / static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations() * n);
  double neighbours = 0;
  for (int i = 0; i < n; ++i) neighbours += features[static_cast<size_t>(i) * kRawFeatureCount + kNAC];
  state.counters["mean_nAC"] = neighbours / n;
  state.counters["vs_naive"] = naive_seconds_per_tick / grid_seconds_per_tick;  // grid rate / naive rate
}

void BM_BoidsSpread(benchmark::State& state) { RunBoids(state, 0.0); }
void BM_BoidsFlocking(benchmark::State& state) { RunBoids(state, 0.1); }

BENCHMARK(BM_BoidsSpread)->Arg(200)->Arg(1000)->Arg(5000);
BENCHMARK(BM_BoidsFlocking)->Arg(200)->Arg(1000)->Arg(5000);

}  // namespace
}  // namespace comot

BENCHMARK_MAIN();
