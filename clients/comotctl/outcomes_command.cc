// `comotctl outcomes`: the outcome experiment (experiments/outcomes/) on the platform simulations
// over several seeds, seeds running in parallel, written as docs/outcomes.md (`make outcomes`).
#include <chrono>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "clients/comotctl/cli_support.h"
#include "clients/comotctl/commands.h"
#include "clients/comotctl/platforms.h"
#include "experiments/outcomes/outcome_report.h"

namespace comot::cli {
namespace {

struct OutcomeFlags {
  std::string out = "docs/outcomes.md";
  int seeds = 5;
  uint64_t first_seed = 1;
  int uniform_starts = 10;
  std::vector<std::string> platforms = {"pioneer", "pioneer-spread", "sphero"};
  int threads = 0;
  bool quick = false;
};

std::string Title(const std::string& key) {
  if (key == "pioneer") return "Pioneer 3-DX, lab deployment (4 × 4 m start area, soft wall push; Bullet, 8 robots)";
  if (key == "pioneer-spread") return "Pioneer 3-DX, spread deployment (20 × 20 m start area, hard sonar push)";
  return "Sphero BOLT (simulation, 3 robots in 2 × 2 m)";
}

std::string Command(const OutcomeFlags& f) {
  std::ostringstream out;
  out << "comotctl outcomes --out " << f.out << " --seeds " << f.seeds << " --first-seed " << f.first_seed
      << " --uniform-starts " << f.uniform_starts << (f.quick ? " --quick" : "");
  return out.str();
}

void RunOutcomes(const OutcomeFlags& f) {
  const auto started = std::chrono::steady_clock::now();
  const KnowledgeBase kb = LoadKnowledgeBase("");
  const ComotPolicy policy = LoadPolicy("", kb);
  const SourceStatistics source = LoadSourceStatistics("");
  experiments::OutcomeSpec spec;
  spec.uniform_starts = f.uniform_starts;
  if (f.quick) {
    spec.episode_windows = 20;
    spec.max_growth_iterations = 4;
  }
  std::vector<experiments::PlatformOutcomes> platforms;
  std::vector<std::vector<Preset>> presets;
  for (const std::string& key : f.platforms) {
    if (!KnownPlatform(key)) {
      throw CommandError("outcomes: this build has no platform '" + key + "'");
    }
    platforms.push_back({key, Title(key), std::vector<experiments::SeedOutcome>(static_cast<size_t>(f.seeds))});
    presets.push_back(PlatformPresets(MakePlatform(key)->description()));
  }
  const int threads = f.threads > 0 ? f.threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::mutex progress_mutex;
  ProgressBar bar("outcomes", "seeds");
  int64_t done = 0;
  const size_t seeds = static_cast<size_t>(f.seeds);
  RunParallel(platforms.size() * seeds, threads, [&](size_t task) {
    const size_t p = task / seeds;
    const uint64_t seed = f.first_seed + task % seeds;
    const std::string key = platforms[p].key;
    const experiments::OutcomeInputs in{kb, policy, source, presets[p], [key] { return MakePlatform(key); }};
    platforms[p].seeds[task % seeds] =
        Require(experiments::RunOutcomeSeed(seed, spec, in), key + " seed " + std::to_string(seed));
    const std::lock_guard lock(progress_mutex);
    bar.Update(++done, static_cast<int64_t>(platforms.size() * seeds), key + " seed " + std::to_string(seed));
  });
  bar.Finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  experiments::OutcomeReportContext context;
  context.command = Command(f);
  context.spec = spec;
  context.where = FormatSeconds(wall) + " wall on " + std::to_string(threads) + " worker thread(s), " +
                  std::to_string(std::thread::hardware_concurrency()) + " hardware threads";
  const std::filesystem::path out(f.out);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  WriteFile(f.out, experiments::OutcomeReport(platforms, context));
  std::cout << "outcome experiment: " << platforms.size() << " platform(s) x " << f.seeds << " seed(s) in "
            << FormatSeconds(wall) << " -> " << f.out << "\n";
}

}  // namespace

void AddOutcomeCommands(CLI::App& app, const GlobalOptions&) {
  auto flags = std::make_shared<OutcomeFlags>();
  CLI::App* outcomes = app.add_subcommand(
      "outcomes", "Do tuned robots swarm? Every method's tuned random configurations judged by the ground truth");
  outcomes->add_option("--out", flags->out, "Markdown report")->capture_default_str();
  outcomes->add_option("--seeds", flags->seeds, "How many seeds")->capture_default_str()->check(CLI::Range(1, 100));
  outcomes->add_option("--first-seed", flags->first_seed, "Seeds first-seed … first-seed + seeds − 1")
      ->capture_default_str();
  outcomes->add_option("--uniform-starts", flags->uniform_starts,
                       "Configurations drawn uniformly within the bounds per seed, besides the random presets")
      ->capture_default_str()->check(CLI::Range(0, 1000));
  outcomes->add_option("--platforms", flags->platforms, "Platform simulations")->capture_default_str()->delimiter(',');
  outcomes->add_option("--threads", flags->threads, "Worker threads (0: one per core)")->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  outcomes->add_flag("--quick", flags->quick, "Smoke run: 20-window episodes, at most 4 growth iterations");
  outcomes->callback([flags] { RunOutcomes(*flags); });
}

}  // namespace comot::cli
