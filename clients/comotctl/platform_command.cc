// `comotctl platform list|run`: run a configuration on a platform simulation; write the trajectory
// (CSV and a picture like the paper's Fig. 11); report coverage (Table 4) and reward.
#include <iostream>
#include <sstream>

#include "clients/comotctl/cli_support.h"
#include "clients/comotctl/commands.h"
#include "experiments/svg_chart.h"
#include "clients/comotctl/platforms.h"
#include "experiments/simulation.h"
#include "engine/coverage/coverage.h"
#include "engine/platform/trajectory_features.h"
#include "engine/transfer/robot_recognition.h"

namespace comot::cli {

using experiments::Path;
using experiments::TrajectoryChart;
namespace {

constexpr const char* kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                                    "#8c564b", "#e377c2", "#17becf"};

struct RunOptions {
  std::string platform, preset, params, out;
  double seconds = 120.0;
  uint64_t seed = 1;
  std::string kb;
};

void Run(const RunOptions& o, bool json) {
  std::unique_ptr<SwarmPlatform> platform = MakePlatform(o.platform);
  const PlatformDescription& d = platform->description();
  const SwarmParams params = ResolveParams(d.name, o.preset, o.params);
  Require(Validate(d, params), "configuration");
  const KnowledgeBase kb = LoadKnowledgeBase(o.kb);
  const int ticks = experiments::TicksFor(d, o.seconds);
  platform->Reset(o.seed);
  const Trajectory trajectory = platform->Run(params, ticks);

  const std::string prefix = o.out.empty() ? d.name + "-" + (o.preset.empty() ? "custom" : o.preset) : o.out;
  std::ostringstream csv;
  csv << "seconds,robot,x,y,vx,vy,heading\n";
  std::vector<Path> paths(static_cast<size_t>(d.agent_count));
  for (size_t r = 0; r < paths.size(); ++r) {
    paths[r].name = "robot " + std::to_string(r + 1);
    paths[r].colour = kColours[r % std::size(kColours)];
  }
  for (const TrajectoryFrame& f : trajectory.frames) {
    for (size_t r = 0; r < f.swarm.size(); ++r) {
      csv << f.seconds << ',' << r + 1 << ',' << f.swarm.x[r] << ',' << f.swarm.y[r] << ',' << f.swarm.vx[r] << ','
          << f.swarm.vy[r] << ',' << f.heading[r] << '\n';
      if (r < paths.size() && paths.size() <= 8) {
        paths[r].x.push_back(f.swarm.x[r]);
        paths[r].y.push_back(f.swarm.y[r]);
      }
    }
  }
  WriteFile(prefix + ".csv", csv.str());
  if (paths.size() <= 8) {
    WriteFile(prefix + ".svg", TrajectoryChart(d.name + " " + (o.preset.empty() ? "custom" : o.preset) + ", " +
                                                   Fixed(o.seconds, 0) + " s",
                                               d.length_unit, d.arena_width, d.arena_height, paths));
  }

  const CoverageCurve coverage = MeasureCoverage(trajectory, d);
  // Reward of the robot data as the knowledge base sees it without a transfer library: ten-tick
  // windows of the robots' own features (`comotctl transfer tune` judges through a library).
  const std::vector<double> fractions =
      RobotWindowFractions(TrajectoryFeatures(trajectory, params), 10 * static_cast<size_t>(d.agent_count), kb, nullptr);
  double reward = 0.0;
  for (double f : fractions) reward += Reward(f);
  const int windows = static_cast<int>(fractions.size());
  if (json) {
    std::cout << nlohmann::json{{"platform", d.name},
                                {"preset", o.preset},
                                {"params", ParamsToJson(params)},
                                {"seconds", o.seconds},
                                {"ticks", ticks},
                                {"trajectory_csv", prefix + ".csv"},
                                {"coverage_percent", coverage.max_percent},
                                {"seconds_to_max_coverage", coverage.seconds_to_max},
                                {"windows", windows},
                                {"reward_without_transfer", reward}}
                     .dump(2)
              << "\n";
    return;
  }
  std::cout << d.name << " " << (o.preset.empty() ? "custom" : o.preset) << ": " << FormatParamAssignments(params) << "\n"
            << ticks << " ticks (" << Fixed(o.seconds, 1) << " s) -> " << prefix << ".csv"
            << (paths.size() <= 8 ? ", " + prefix + ".svg" : "") << "\n"
            << "coverage " << Fixed(coverage.max_percent, 0) << " % of the 10 x 10 grid, reached at "
            << Fixed(coverage.seconds_to_max, 1) << " s\n"
            << "reward without transfer " << Fixed(reward, 1) << " over " << windows
            << " ten-tick windows (knowledge base on untransferred robot features)\n";
}

}  // namespace

void AddPlatformCommands(CLI::App& app, const GlobalOptions& global) {
  CLI::App* platform = app.add_subcommand("platform", "Robot platform simulations: list, run");
  platform->require_subcommand(1);

  CLI::App* list = platform->add_subcommand("list", "The platforms and their parameter bounds");
  list->callback([&global] {
    nlohmann::json out = nlohmann::json::array();
    Table table({"platform", "robots", "arena", "tick", "bounds"});
    for (const std::string& name : PlatformNames()) {
      const PlatformDescription d = MakePlatform(name)->description();
      std::string bounds;
      nlohmann::json b = nlohmann::json::object();
      for (int i = 0; i < kParamCount; ++i) {
        bounds += (i ? " " : "") + std::string(kParamNames[i]) + "[" + Fixed(d.bounds[i].min, 2) + "," + Fixed(d.bounds[i].max, 2) + "]";
        b[std::string(kParamNames[i])] = {d.bounds[i].min, d.bounds[i].max};
      }
      table.Add({d.name, std::to_string(d.agent_count), Fixed(d.arena_width, 0) + " x " + Fixed(d.arena_height, 0) + " " + d.length_unit,
                 d.tick_seconds > 0 ? Fixed(d.tick_seconds, 2) + " s" : "1 step", bounds});
      out.push_back({{"name", d.name}, {"robots", d.agent_count}, {"arena", {d.arena_width, d.arena_height}},
                     {"length_unit", d.length_unit}, {"speed_unit", d.speed_unit}, {"tick_seconds", d.tick_seconds}, {"bounds", b}});
    }
    std::cout << (global.json ? out.dump(2) + "\n" : table.Render());
  });

  auto o = std::make_shared<RunOptions>();
  CLI::App* run = platform->add_subcommand("run", "Run a preset or configuration; write trajectory CSV and picture; print coverage and reward");
  run->add_option("platform", o->platform, "boids, pioneer or sphero")->required();
  run->add_option("preset", o->preset, "Preset name (e.g. SR3, SC1; see `comotctl presets`)");
  run->add_option("--params", o->params, "Name=value,... over the preset (or all 11 without one)");
  run->add_option("--seconds", o->seconds, "Simulated seconds (boids: ticks)")->capture_default_str()->check(CLI::PositiveNumber);
  run->add_option("--seed", o->seed, "Seed of the start poses and the rule draws")->capture_default_str();
  run->add_option("--out", o->out, "Output prefix for .csv and .svg (default: PLATFORM-PRESET)");
  run->add_option("--kb", o->kb, "Knowledge base JSON (default: the bundled one)");
  run->callback([o, &global] { Run(*o, global.json); });
}

}  // namespace comot::cli
