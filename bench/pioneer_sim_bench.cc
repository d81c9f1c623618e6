// Real-time factor of the Bullet Pioneer swarm on one core: simulated seconds per wall-clock second
// for eight robots under each of the paper's Pioneer presets (Tables 1–2), 120 s simulated each, and
// for the physics and sonars alone (robots driven open loop, without the boid controller).
//   pioneer_sim_bench [--seconds 120]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "data/bundled_data.h"
#include "engine/platform/presets.h"
#include "robot_gateways/pioneer_sim/pioneer_swarm.h"

namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace comot;
  double simulated = 120.0;
  if (argc == 3 && std::string(argv[1]) == "--seconds") simulated = std::atof(argv[2]);
  Result<std::vector<Preset>> presets = ParsePresets(embedded::PresetsJson());
  if (!presets.ok()) {
    std::fprintf(stderr, "%s\n", presets.status().message().c_str());
    return 1;
  }
  PioneerSwarm swarm;
  const int ticks = static_cast<int>(simulated / swarm.description().tick_seconds);

  std::printf("%-8s %12s %12s\n", "preset", "wall s", "real-time x");
  double total_wall = 0.0;
  int runs = 0;
  for (const Preset& preset : *presets) {
    if (preset.platform != "pioneer3dx") continue;
    swarm.Reset(1);
    const auto start = Clock::now();
    swarm.Run(preset.params, ticks);
    const double wall = SecondsSince(start);
    std::printf("%-8s %12.3f %12.1f\n", preset.name.c_str(), wall, simulated / wall);
    total_wall += wall;
    ++runs;
  }
  std::printf("all presets: %.1f x real time (%d robots, %.0f s simulated each)\n",
              runs * simulated / total_wall, swarm.robot_count(), simulated);

  swarm.Reset(1);
  const auto start = Clock::now();
  for (int i = 0; i < swarm.robot_count(); ++i) swarm.DriveOpenLoop(i, 0.3, 0.2, ticks / 8);
  std::printf("physics and sonars only: %.1f x real time\n", simulated / SecondsSince(start));
  return 0;
}
