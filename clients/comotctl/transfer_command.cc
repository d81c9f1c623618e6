// `comotctl transfer ...`: the boid source statistics, one-shot and iterative transfer libraries of
// a platform simulation, their recognition of the platform's presets, and tuning through them.
#include <iostream>

#include "clients/comotctl/cli_support.h"
#include "clients/comotctl/commands.h"
#include "clients/comotctl/platforms.h"
#include "experiments/simulation.h"
#include "engine/coverage/coverage.h"
#include "engine/transfer/library_growth.h"
#include "engine/transfer/robot_recognition.h"

namespace comot::cli {
namespace {

struct LibraryFlags {
  std::string configuration = "grounded", mode = "robust", selection = "same_name", view = "recognition", balance = "class_balanced";
  std::string source;  // source statistics file; empty: bundled
  double seconds = 30.0;  // robot time per recorded behaviour (the paper's ≈ 30 s per scenario)
  uint64_t seed = 1;
};

void AddLibraryFlags(CLI::App* command, LibraryFlags& f) {
  command->add_option("--configuration", f.configuration,
                      "How parameters cross: grounded (physical similarity, then made feasible for the robot; the "
                      "server's default too), algorithm1 (the paper) or bounds (linear between the platforms' bounds)")
      ->capture_default_str()->check(CLI::IsMember({"algorithm1", "bounds", "grounded"}));
  command->add_option("--mode", f.mode, "paper (Eq. 3) or robust (location and scale, clamped)")
      ->capture_default_str()->check(CLI::IsMember({"paper", "robust"}));
  command->add_option("--selection", f.selection, "Similar feature S': same_name, min_kld or max_kld")
      ->capture_default_str()->check(CLI::IsMember({"same_name", "min_kld", "max_kld"}));
  command->add_option("--view", f.view, "Temporal features: recognition, recognition7 or raw12")
      ->capture_default_str()->check(CLI::IsMember({"recognition", "recognition7", "raw12"}));
  command->add_option("--balance", f.balance, "Class share of the boid statistics: class_balanced or robot_share")
      ->capture_default_str()->check(CLI::IsMember({"class_balanced", "robot_share"}));
  command->add_option("--source", f.source, "Boid source statistics JSON (default: the bundled one)");
  command->add_option("--seconds", f.seconds, "Platform seconds recorded per behaviour")
      ->capture_default_str()->check(CLI::PositiveNumber);
  command->add_option("--seed", f.seed, "Seed of the robot placements and the tuning swarms")->capture_default_str();
}

LibraryOptions ToOptions(const LibraryFlags& f) {
  LibraryOptions o;
  o.configuration = *ConfigurationTransferFromName(f.configuration);
  o.transfer.mode = *ModeFromName(f.mode);
  o.transfer.selection = *SelectionFromName(f.selection);
  o.view = *ViewFromName(f.view);
  o.balance = *BalanceFromName(f.balance);
  return o;
}

TransferLibrary LoadLibrary(const std::string& path) { return Require(TransferLibrary::FromJson(ReadFile(path)), path); }

std::string MappingTable(const TransferMapping& m) {
  Table t({"feature", "S'", "KLD", "robot mean", "robot sd", "boid mean", "boid sd", "note"});
  for (const FeatureMapping& f : m.features) {
    t.Add({m.target_names[f.target], m.source_names[f.source], Fixed(f.kld, 3), Fixed(f.target_stats.mean, 3),
           Fixed(f.target_stats.sd, 3), Fixed(f.source_stats.mean, 3), Fixed(f.source_stats.sd, 3),
           f.degenerate ? "degenerate: maps to the boid mean" : ""});
  }
  return t.Render();
}

void PrintLibrary(const TransferLibrary& lib, const std::string& path) {
  std::cout << lib.platform << " library -> " << path << ": " << ConfigurationTransferName(lib.options.configuration)
            << " configuration transfer, " << ModeName(lib.options.transfer.mode) << " mode, "
            << SelectionName(lib.options.transfer.selection) << ", " << ViewName(lib.options.view) << " view, "
            << BalanceName(lib.options.balance) << " source (share " << Fixed(lib.source_structured_share, 2) << ")\n"
            << lib.random_behaviours << " random + " << lib.collective_behaviours << " collective behaviours, "
            << lib.metrics.robot_rows << " robot rows, built in " << FormatSeconds(lib.metrics.build_seconds) << "\n\n"
            << "configuration R2B\n" << MappingTable(lib.config_r2b) << "\ntemporal features R2B\n"
            << MappingTable(lib.features_r2b);
}

void Build(const std::string& platform_name, const LibraryFlags& f, const std::string& out, bool json) {
  std::shared_ptr<SwarmPlatform> platform = MakePlatform(platform_name);
  const PlatformDescription d = platform->description();
  const SourceStatistics source = LoadSourceStatistics(f.source);
  const RobotDataset data = Require(RecordPresets(PlatformPresets(d), experiments::FreshPlacements(platform, f.seed), experiments::TicksFor(d, f.seconds)),
                                    "recording the presets");
  const TransferLibrary lib = Require(BuildLibrary(source, data, d, ToOptions(f)), "library");
  WriteFile(out, lib.ToJson());
  if (json) {
    std::cout << lib.ToJson() << "\n";
  } else {
    PrintLibrary(lib, out);
  }
}

void Grow(const std::string& platform_name, const LibraryFlags& f, int max_iterations, const std::string& policy_path,
          const std::string& out, bool json) {
  std::shared_ptr<SwarmPlatform> platform = MakePlatform(platform_name);
  const PlatformDescription d = platform->description();
  const SourceStatistics source = LoadSourceStatistics(f.source);
  const KnowledgeBase kb = LoadKnowledgeBase("");
  const ComotPolicy policy = LoadPolicy(policy_path, kb);
  const RunOnPlatform run = experiments::FreshPlacements(platform, f.seed);
  const RobotDataset initial =
      Require(RecordPresets(PlatformPresets(d, "random"), run, experiments::TicksFor(d, f.seconds)), "recording the random presets");
  GrowthSpec spec;
  spec.library = ToOptions(f);
  spec.ticks_per_behaviour = experiments::TicksFor(d, f.seconds);
  spec.max_iterations = max_iterations;
  spec.seed = f.seed;
  nlohmann::json history = nlohmann::json::array();
  Table table({"iteration", "tuned", "robot configuration", "f (tuned run)", "random", "collective", "mean KLD"});
  const TunerFactory comot = [&](uint64_t) { return std::make_unique<ComotTuner>(policy); };
  const GrowthResult grown = Require(
      GrowLibrary(source, initial, d, run, comot, kb, spec,
                  [&](const GrowthIteration& it, const RobotDataset&) {
                    history.push_back({{"iteration", it.iteration}, {"tuned_from", it.tuned_from},
                                       {"robot_params", ParamsToJson(it.tuning.robot_chosen)},
                                       {"tuned_structured_fraction", it.tuned_structured_fraction},
                                       {"random", it.library.random_behaviours},
                                       {"collective", it.library.collective_behaviours},
                                       {"mean_feature_kld", it.library.metrics.mean_feature_kld}});
                    table.Add({std::to_string(it.iteration), it.tuned_from,
                               it.iteration ? FormatParamAssignments(it.tuning.robot_chosen) : "",
                               it.iteration ? Fixed(it.tuned_structured_fraction, 2) : "",
                               std::to_string(it.library.random_behaviours),
                               std::to_string(it.library.collective_behaviours),
                               Fixed(it.library.metrics.mean_feature_kld, 3)});
                    if (!json) std::cerr << "iteration " << it.iteration << " stored\n";
                    return Status::Ok();
                  }),
      "library growth");
  WriteFile(out, grown.library.ToJson());
  if (json) {
    std::cout << nlohmann::json{{"library", out}, {"balanced", grown.balanced}, {"history", history}}.dump(2) << "\n";
    return;
  }
  std::cout << table.Render() << "\n"
            << (grown.balanced ? "balanced" : "not balanced (iteration cap)") << " after " << grown.iterations
            << " iterations -> " << out << "\n";
}

void Recognise(const std::string& platform_name, const std::string& library_path, const LibraryFlags& f, bool json) {
  std::shared_ptr<SwarmPlatform> platform = MakePlatform(platform_name);
  const PlatformDescription d = platform->description();
  const KnowledgeBase kb = LoadKnowledgeBase("");
  const std::optional<TransferLibrary> lib =
      library_path.empty() ? std::nullopt : std::optional<TransferLibrary>(LoadLibrary(library_path));
  Require(CheckCompatible(kb, lib ? &*lib : nullptr), "library");
  const RobotDataset data = Require(
      RecordPresets(PlatformPresets(d), experiments::FreshPlacements(platform, f.seed + 1000), experiments::TicksFor(d, f.seconds)), "recording");
  const RecognitionScores s = EvaluateRecognition(data, kb, lib ? &*lib : nullptr);
  if (json) {
    std::cout << nlohmann::json{{"row_accuracy", s.row_accuracy}, {"row_precision", s.row_precision},
                                {"row_recall", s.row_recall}, {"behaviour_accuracy", s.behaviour_accuracy},
                                {"behaviour_fractions", s.behaviour_fractions}}
                     .dump(2)
              << "\n";
    return;
  }
  Table t({"preset", "label", "structured rows"});
  for (size_t i = 0; i < data.behaviours.size(); ++i) {
    t.Add({data.behaviours[i].name, data.behaviours[i].collective ? "collective" : "random",
           Fixed(100 * s.behaviour_fractions[i], 1) + " %"});
  }
  std::cout << t.Render() << "per row: accuracy " << Fixed(s.row_accuracy, 3) << ", precision "
            << Fixed(s.row_precision, 3) << ", recall " << Fixed(s.row_recall, 3) << "; per behaviour: accuracy "
            << Fixed(s.behaviour_accuracy, 3) << (lib ? "" : " (no transfer)") << "\n";
}

struct TuneFlags {
  std::string library, preset, params, policy;
  int windows = 100;
};

void Tune(const std::string& platform_name, const TuneFlags& t, const LibraryFlags& f, bool json) {
  std::shared_ptr<SwarmPlatform> platform = MakePlatform(platform_name);
  const PlatformDescription d = platform->description();
  const KnowledgeBase kb = LoadKnowledgeBase("");
  const ComotPolicy policy = LoadPolicy(t.policy, kb);
  const std::optional<TransferLibrary> lib =
      t.library.empty() ? std::nullopt : std::optional<TransferLibrary>(LoadLibrary(t.library));
  const TransferLibrary* library = lib ? &*lib : nullptr;
  Require(CheckCompatible(kb, library), "library");
  const SwarmParams start = ResolveParams(d.name, t.preset, t.params);
  Require(Validate(d, start), "configuration");
  ComotTuner tuner(policy);
  const RobotTuning tuned = TuneRobot(library, d, start, tuner, kb, {}, f.seed);
  const RunOnPlatform run = experiments::FreshPlacements(platform, f.seed);
  const RobotEpisode before = Require(RunRobotEpisode(run, start, t.windows, 10, kb, library), "untuned run");
  const RobotEpisode after = Require(RunRobotEpisode(run, tuned.robot_chosen, t.windows, 10, kb, library), "tuned run");
  const CoverageCurve cov_before = MeasureCoverage(before.trajectory, d), cov_after = MeasureCoverage(after.trajectory, d);
  if (json) {
    std::cout << nlohmann::json{{"start", ParamsToJson(start)},
                                {"boid_start", ParamsToJson(tuned.boid_start)},
                                {"boid_chosen", ParamsToJson(tuned.boid_chosen)},
                                {"tuned", ParamsToJson(tuned.robot_chosen)},
                                {"tune_seconds", tuned.seconds},
                                {"untuned_reward", before.cumulative_reward},
                                {"tuned_reward", after.cumulative_reward},
                                {"untuned_coverage_percent", cov_before.max_percent},
                                {"tuned_coverage_percent", cov_after.max_percent}}
                     .dump(2)
              << "\n";
    return;
  }
  std::cout << "start (robot)  " << FormatParamAssignments(start) << "\n"
            << "start (boids)  " << FormatParamAssignments(tuned.boid_start) << "\n"
            << "tuned (boids)  " << FormatParamAssignments(tuned.boid_chosen) << "\n"
            << "tuned (robot)  " << FormatParamAssignments(tuned.robot_chosen) << "\n"
            << "tuned in " << FormatSeconds(tuned.seconds) << " (" << tuned.boid_trace.size() << " CoMoT steps)\n"
            << "cumulative reward over " << t.windows << " windows on " << d.name << (library ? " through the library" : " without transfer")
            << ": untuned " << Fixed(before.cumulative_reward, 1) << ", tuned " << Fixed(after.cumulative_reward, 1) << "\n"
            << "coverage: untuned " << Fixed(cov_before.max_percent, 0) << " %, tuned " << Fixed(cov_after.max_percent, 0) << " %\n";
}

}  // namespace

void AddTransferCommands(CLI::App& app, const GlobalOptions& global) {
  CLI::App* transfer = app.add_subcommand("transfer", "Transfer libraries between boids and a robot platform");
  transfer->require_subcommand(1);

  auto dataset = std::make_shared<DatasetOptions>();
  auto stats_out = std::make_shared<std::string>();
  CLI::App* stats = transfer->add_subcommand("source-statistics", "Summarise a generated boid data set per class and view");
  AddDatasetOptions(stats, *dataset);
  stats->add_option("--out", *stats_out, "Output JSON")->required();
  stats->callback([dataset, stats_out] {
    const DatasetSpec spec = ToSpec(*dataset);
    GeneratedDataset data = GenerateWithProgress(spec);
    data.train.Append(data.test);
    const SourceStatistics s = Require(
        ComputeSourceStatistics(data.train, kDefaultFineBins,
                                {{"seed", spec.seed}, {"rows", data.train.rows()}, {"rater", dataset->rater},
                                 {"windows", data.train.windows.size()},
                                 {"structured_windows", data.train.CountLabel(1)}}),
        "source statistics");
    WriteFile(*stats_out, s.ToJson());
    std::cout << "source statistics " << s.Id() << " of " << data.train.rows() << " rows -> " << *stats_out << "\n";
  });

  auto flags = std::make_shared<LibraryFlags>();
  auto platform = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  CLI::App* build = transfer->add_subcommand("build", "One-shot library (Fig. 3) from the platform's random and collective presets");
  build->add_option("platform", *platform, "pioneer or sphero")->required();
  AddLibraryFlags(build, *flags);
  build->add_option("--out", *out, "Library JSON")->required();
  build->callback([=, &global] { Build(*platform, *flags, *out, global.json); });

  auto max_iterations = std::make_shared<int>(GrowthSpec{}.max_iterations);
  auto policy = std::make_shared<std::string>();
  CLI::App* grow = transfer->add_subcommand("grow", "Iterative library (Fig. 4) from the random presets only");
  grow->add_option("platform", *platform, "pioneer or sphero")->required();
  AddLibraryFlags(grow, *flags);
  grow->add_option("--max-iterations", *max_iterations, "Stop after this many added behaviours")->capture_default_str();
  grow->add_option("--policy", *policy, "CoMoT policy JSON (default: the bundled one)");
  grow->add_option("--out", *out, "Library JSON")->required();
  grow->callback([=, &global] { Grow(*platform, *flags, *max_iterations, *policy, *out, global.json); });

  auto library = std::make_shared<std::string>();
  CLI::App* show = transfer->add_subcommand("show", "Print a library's mappings");
  show->add_option("library", *library, "Library JSON")->required();
  show->callback([=, &global] {
    const TransferLibrary lib = LoadLibrary(*library);
    if (global.json) {
      std::cout << lib.ToJson() << "\n";
    } else {
      PrintLibrary(lib, *library);
    }
  });

  CLI::App* recognise = transfer->add_subcommand("recognise", "Table 3: the knowledge base on fresh runs of every preset");
  recognise->add_option("platform", *platform, "pioneer or sphero")->required();
  recognise->add_option("--library", *library, "Library JSON (default: none, the no-transfer baseline)");
  AddLibraryFlags(recognise, *flags);
  recognise->callback([=, &global] { Recognise(*platform, *library, *flags, global.json); });

  auto tune = std::make_shared<TuneFlags>();
  CLI::App* tune_cmd = transfer->add_subcommand("tune", "Fig. 5: tune a robot configuration through a library and run it");
  tune_cmd->add_option("platform", *platform, "pioneer or sphero")->required();
  tune_cmd->add_option("preset", tune->preset, "Start preset (e.g. SR1)");
  tune_cmd->add_option("--params", tune->params, "Name=value,... over the preset");
  tune_cmd->add_option("--library", tune->library, "Library JSON (default: none, the no-transfer baseline)");
  tune_cmd->add_option("--policy", tune->policy, "CoMoT policy JSON (default: the bundled one)");
  tune_cmd->add_option("--windows", tune->windows, "Ten-tick windows of the evaluation run")->capture_default_str();
  AddLibraryFlags(tune_cmd, *flags);
  tune_cmd->callback([=, &global] { Tune(*platform, *tune, *flags, global.json); });
}

}  // namespace comot::cli
