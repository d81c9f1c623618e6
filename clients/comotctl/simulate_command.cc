// `comotctl simulate|demo|presets`: run boid configurations and show how they are recognised.
#include <fstream>
#include <iostream>

#include "clients/comotctl/cli_support.h"
#include "clients/comotctl/commands.h"
#include "engine/platform/param_sampling.h"
#include "engine/platform/platform_description.h"
#include "engine/recognition/window_scoring.h"

namespace comot::cli {
namespace {

constexpr int kTicksPerWindow = 10;

struct SimulateOptions {
  std::string preset, params, kb, trajectory, rater = "local";
  int windows = 100;
  int agents = 200;
  uint64_t seed = 1;
};

RaterConfig RaterByName(const std::string& name) {
  RaterConfig config;
  config.kind = *RaterFromName(name);
  return config;
}

void Simulate(const SimulateOptions& o, bool json) {
  const PlatformDescription boids = BoidPlatform();
  const SwarmParams params = ResolveParams("boids", o.preset, o.params);
  Require(Validate(boids, params), "configuration");
  const KnowledgeBase kb = LoadKnowledgeBase(o.kb);
  BoidSimulator sim({o.agents, boids.arena_width, boids.arena_height}, params, o.seed);
  Rater rater(RaterByName(o.rater));

  std::ofstream trajectory;
  FrameObserver observer;
  if (!o.trajectory.empty()) {
    trajectory.open(o.trajectory, std::ios::trunc);
    if (!trajectory) throw CommandError("cannot open '" + o.trajectory + "' for writing");
    trajectory << "tick,agent,x,y,vx,vy\n";
    observer = [&trajectory](const SwarmFrame& f, int64_t tick) {
      for (size_t i = 0; i < f.size(); ++i) {
        trajectory << tick << ',' << i << ',' << f.x[i] << ',' << f.y[i] << ',' << f.vx[i] << ','
                   << f.vy[i] << '\n';
      }
    };
  }
  const std::vector<WindowScore> scores = ScoreWindows(sim, kb, rater, o.windows, kTicksPerWindow, observer);
  if (trajectory.is_open() && !trajectory.flush()) throw CommandError("writing '" + o.trajectory + "' failed");
  const EpisodeSummary summary = Summarise(scores);

  if (json) {
    nlohmann::json windows = nlohmann::json::array();
    for (const WindowScore& w : scores) {
      windows.push_back({{"start_tick", w.start_tick},
                         {"flocking_share", w.measures.flocking_share},
                         {"polarisation", w.measures.polarisation},
                         {"largest_group", w.measures.largest_group},
                         {"rater_structured", w.rater_structured},
                         {"structured_fraction", w.structured_fraction},
                         {"reward", w.reward}});
    }
    std::cout << nlohmann::json{{"params", ParamsToJson(params)},
                                {"rater", o.rater},
                                {"windows", windows},
                                {"cumulative_reward", summary.cumulative_reward},
                                {"rater_structured_windows", summary.rater_structured_windows}}
                     .dump(2)
              << "\n";
    return;
  }
  std::cout << "configuration " << FormatParamAssignments(params) << "\n";
  Table table({"window", "ticks", "flocking", "polarisation", "largest group", "rater", "kb f", "reward"});
  for (size_t w = 0; w < scores.size(); ++w) {
    const WindowScore& s = scores[w];
    table.Add({std::to_string(w + 1),
               std::to_string(s.start_tick) + "-" + std::to_string(s.start_tick + kTicksPerWindow - 1),
               Fixed(s.measures.flocking_share, 2), Fixed(s.measures.polarisation, 2),
               Fixed(s.measures.largest_group, 2), s.rater_structured ? "structured" : "unstructured",
               Fixed(s.structured_fraction, 3), Fixed(s.reward, 2)});
  }
  std::cout << table.Render();
  std::cout << "cumulative reward " << Fixed(summary.cumulative_reward, 1) << " over " << summary.windows
            << " windows ([250, 500] reads as likely collective); rater: "
            << summary.rater_structured_windows << "/" << summary.windows << " windows structured\n";
}

// Shows the recognition chain on the bundled presets and a few uniformly sampled configurations.
void Demo(const std::string& kb_path, bool json) {
  const PlatformDescription boids = BoidPlatform();
  const KnowledgeBase kb = LoadKnowledgeBase(kb_path);
  std::vector<std::pair<std::string, SwarmParams>> cases;
  std::vector<std::string> intents;
  for (const Preset& p : BundledPresets()) {
    if (p.platform != "boids") continue;
    cases.emplace_back(p.name, p.params);
    intents.push_back(p.intent);
  }
  Rng rng(2023);
  for (int i = 1; i <= 3; ++i) {
    cases.emplace_back("uniform-" + std::to_string(i), SampleUniform(boids, rng));
    intents.push_back("sampled");
  }
  constexpr int kWindows = 100;
  nlohmann::json out = nlohmann::json::array();
  Table table({"configuration", "intent", "rater (last window)", "rater windows", "kb verdict", "kb f (mean)",
               "100-window reward"});
  for (size_t c = 0; c < cases.size(); ++c) {
    BoidSimulator sim({}, cases[c].second, 7);
    Rater rater{RaterConfig{}};
    const std::vector<WindowScore> scores = ScoreWindows(sim, kb, rater, kWindows, kTicksPerWindow);
    const EpisodeSummary s = Summarise(scores);
    const bool kb_structured = s.cumulative_reward >= 250.0;
    const std::string last = scores.back().rater_structured ? "structured" : "unstructured";
    table.Add({cases[c].first, intents[c], last,
               std::to_string(s.rater_structured_windows) + "/" + std::to_string(kWindows),
               kb_structured ? "collective" : "not collective", Fixed(s.mean_structured_fraction, 3),
               Fixed(s.cumulative_reward, 1)});
    out.push_back({{"configuration", cases[c].first},
                   {"intent", intents[c]},
                   {"params", ParamsToJson(cases[c].second)},
                   {"rater_last_window_structured", scores.back().rater_structured},
                   {"rater_structured_windows", s.rater_structured_windows},
                   {"kb_collective", kb_structured},
                   {"mean_structured_fraction", s.mean_structured_fraction},
                   {"cumulative_reward", s.cumulative_reward}});
  }
  if (json) {
    std::cout << out.dump(2) << "\n";
    return;
  }
  std::cout << "comot engine demonstration: " << kWindows << " windows of " << kTicksPerWindow
            << " ticks per configuration, 200 boids; knowledge base " << kb.HashHex() << " ("
            << kb.tree().LeafCount() << " rules, " << ViewName(kb.view()) << " view), local rater\n"
            << table.Render()
            << "kb verdict: collective when the 100-window reward is >= 250 (the paper's reading)\n";
}

}  // namespace

void AddSimulateCommands(CLI::App& app, const GlobalOptions& global) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* simulate = app.add_subcommand("simulate", "Run a boid configuration; print per-window rater verdict and reward");
  simulate->add_option("--preset", o->preset, "Boid preset (see `comotctl presets`)");
  simulate->add_option("--params", o->params, "Ws=..,Wa=..,... (over the preset, or all 11 without one)");
  simulate->add_option("--windows", o->windows, "Ten-tick windows to run")->capture_default_str()->check(CLI::PositiveNumber);
  simulate->add_option("--agents", o->agents, "Boids")->capture_default_str()->check(CLI::PositiveNumber);
  simulate->add_option("--seed", o->seed, "Seed of the initial swarm and the rule draws")->capture_default_str();
  simulate->add_option("--rater", o->rater, "local or global")->capture_default_str()->check(CLI::IsMember({"local", "global"}));
  simulate->add_option("--kb", o->kb, "Knowledge base JSON (default: the bundled one)");
  simulate->add_option("--trajectory", o->trajectory, "Write every frame to this CSV (tick,agent,x,y,vx,vy)");
  simulate->callback([o, &global] { Simulate(*o, global.json); });

  auto demo_kb = std::make_shared<std::string>();
  CLI::App* demo = app.add_subcommand("demo", "Simulate presets and random configurations: rater label, kb verdict, reward");
  demo->add_option("--kb", *demo_kb, "Knowledge base JSON (default: the bundled one)");
  demo->callback([demo_kb, &global] { Demo(*demo_kb, global.json); });

  CLI::App* presets = app.add_subcommand("presets", "List the bundled presets");
  presets->callback([&global] {
    nlohmann::json out = nlohmann::json::array();
    Table table({"platform", "name", "intent", "parameters", "description"});
    for (const Preset& p : BundledPresets()) {
      table.Add({p.platform, p.name, p.intent, FormatParamAssignments(p.params), p.description});
      out.push_back({{"platform", p.platform}, {"name", p.name}, {"intent", p.intent},
                     {"description", p.description}, {"params", ParamsToJson(p.params)}});
    }
    std::cout << (global.json ? out.dump(2) + "\n" : table.Render());
  });
}

}  // namespace comot::cli
