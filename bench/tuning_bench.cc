// CoMoT figures on one core: environment steps per second and the latency of one tuning
// (≤ 10 ten-tick windows on a running swarm of 200 boids, greedy policy), p50 / p99 over 500
// uniformly sampled starts, for CoMoT and the two baselines, in milliseconds and in boid windows (the
// time one environment step takes on the same machine).
//   tuning_bench [--starts 500]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/common/quantile.h"
#include "data/bundled_data.h"
#include "engine/platform/param_sampling.h"
#include "engine/tuning/comot_policy.h"
#include "engine/tuning/tuning_environment.h"

namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

int main(int argc, char** argv) {
  using namespace comot;
  int starts = 500;
  if (argc == 3 && std::string(argv[1]) == "--starts") starts = std::atoi(argv[2]);
  Result<KnowledgeBase> kb = KnowledgeBase::FromJson(embedded::KnowledgeBaseJson());
  if (!kb.ok()) {
    std::fprintf(stderr, "no bundled knowledge base\n");
    return 1;
  }
  Result<ComotPolicy> policy = ComotPolicy::FromJson(embedded::PolicyJson(), *kb, BoidPlatform());
  if (!policy.ok()) {
    std::fprintf(stderr, "%s\n", policy.status().message().c_str());
    return 1;
  }

  TuningEnvironment env(*kb, {});
  Rng actions(1);
  int steps = 0;
  const auto env_start = Clock::now();
  for (uint64_t episode = 0; episode < 20; ++episode) {
    env.Reset(episode);
    for (bool done = false; !done; ++steps) {
      Eigen::VectorXd a(kParamCount);
      for (int i = 0; i < kParamCount; ++i) a(i) = actions.Uniform(-1, 1);
      done = env.Step(a).done;
    }
  }
  const double env_seconds = std::chrono::duration<double>(Clock::now() - env_start).count();
  std::printf("environment: %.0f steps/s (one step = 10 ticks of 200 boids + 2000 classifications)\n",
              steps / env_seconds);
  // Absolute latencies differ 2–3x between machines of the same kind. A tuning is mostly boid windows
  // (one per evaluation), so its latency over the mean time of one environment step above (a 10-tick
  // window of the same 200-boid swarm, simulated and classified, over the same seeded episodes on every
  // machine) counts windows' worth of work, which a faster or slower core changes little.
  const double window_ms = 1e3 * env_seconds / steps;

  const PlatformDescription boids = BoidPlatform();
  ComotTuner comot(*policy);
  RandomSearchTuner random_search(2);
  HillClimbTuner hill_climb(3);
  for (Tuner* tuner : std::initializer_list<Tuner*>{&comot, &random_search, &hill_climb}) {
    std::vector<double> latency;
    for (int s = 0; s < starts; ++s) {
      Rng rng(static_cast<uint64_t>(s) + 1);
      const SwarmParams start = SampleUniform(boids, rng);
      BoidSimulator sim({}, start, rng.Next());
      BoidWindowEvaluator evaluate(sim, *kb);
      const auto t0 = Clock::now();
      tuner->Tune(start, boids, 10, std::ref(evaluate));
      latency.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    const double p50 = Quantile(latency, 0.5), p99 = Quantile(latency, 0.99);
    std::printf("tune %-13s p50 %.2f ms  p99 %.2f ms  max %.2f ms  (%d starts, budget 10)  = p50 %.1f, p99 %.1f "
                "boid windows of %.3f ms\n",
                tuner->name().c_str(), p50, p99, Quantile(latency, 1.0), starts, p50 / window_ms, p99 / window_ms,
                window_ms);
  }
  return 0;
}
