// `comotctl policy train|evaluate` and `comotctl tune`: the CoMoT actor-critic tuner.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>


#include "clients/comotctl/cli_support.h"
#include "clients/comotctl/commands.h"
#include "experiments/svg_chart.h"
#include "engine/recognition/window_scoring.h"
#include "engine/rl/ppo_checkpoint.h"
#include "engine/tuning/tuner_evaluation.h"
#include "engine/tuning/tuning_environment.h"

namespace comot::cli {

using experiments::Bar;
using experiments::BarChart;
using experiments::LineChart;
using experiments::Series;
namespace {

constexpr int kMovingAverage = 100;

struct TrainOptions {
  int episodes = 2000;
  uint64_t seed = 1;
  int threads = 0;
  int checkpoint_every = 0;
  std::string kb, out, curve, checkpoint, resume;
};

std::string CurvePathFor(const std::string& policy_path) {
  std::filesystem::path p(policy_path);
  return (p.parent_path() / (p.stem().string() + ".curve.csv")).string();
}

std::vector<double> MovingAverage(const std::vector<double>& values, int window) {
  std::vector<double> out;
  double sum = 0.0;
  for (size_t i = 0; i < values.size(); ++i) {
    sum += values[i];
    if (i >= static_cast<size_t>(window)) sum -= values[i - static_cast<size_t>(window)];
    out.push_back(sum / static_cast<double>(std::min(i + 1, static_cast<size_t>(window))));
  }
  return out;
}

void WriteCurve(const std::string& path, const std::vector<double>& returns) {
  std::ostringstream csv;
  csv << "episode,return,moving_average_" << kMovingAverage << "\n";
  const std::vector<double> average = MovingAverage(returns, kMovingAverage);
  for (size_t i = 0; i < returns.size(); ++i) csv << i + 1 << ',' << returns[i] << ',' << average[i] << '\n';
  WriteFile(path, csv.str());
}

std::vector<double> ReadCurve(const std::string& path) {
  std::istringstream in(ReadFile(path));
  std::string line;
  std::getline(in, line);  // header
  std::vector<double> returns;
  while (std::getline(in, line)) {
    const size_t first = line.find(','), second = line.find(',', first + 1);
    if (first == std::string::npos) continue;
    returns.push_back(std::stod(line.substr(first + 1, second - first - 1)));
  }
  return returns;
}

void Train(const TrainOptions& o, bool json) {
  const KnowledgeBase kb = LoadKnowledgeBase(o.kb);
  PpoOptions options;
  options.threads = o.threads;
  PpoLearner learner(kTuningObservationSize, kParamCount, options, o.seed);
  std::vector<double> returns;
  if (!o.resume.empty()) {
    const nlohmann::json saved = nlohmann::json::parse(ReadFile(o.resume), nullptr, false);
    if (saved.is_discarded() || !saved.is_object()) throw CommandError(o.resume + ": not a JSON checkpoint");
    if (saved.value("seed", uint64_t{0}) != o.seed || saved.value("knowledge_base_hash", "") != kb.HashHex()) {
      throw CommandError(o.resume + ": checkpoint of another run (seed " + std::to_string(saved.value("seed", uint64_t{0})) +
                         ", knowledge base " + saved.value("knowledge_base_hash", "?") + ")");
    }
    Require(LoadCheckpoint(saved.value("learner", nlohmann::json()), learner), o.resume);
    returns = saved.value("returns", std::vector<double>{});
  }
  TuningSpec spec;
  const auto started = std::chrono::steady_clock::now();
  ProgressBar bar("training", "episodes");
  // Checkpoints fall on update boundaries, so a resumed run collects exactly the same batches.
  const int per_update = options.episodes_per_update;
  const int every = o.checkpoint_every > 0 ? ((o.checkpoint_every + per_update - 1) / per_update) * per_update : o.episodes;
  while (learner.episodes_done() < o.episodes) {
    const int target = std::min(o.episodes, learner.episodes_done() + every);
    const std::vector<double> chunk = learner.Train(
        [&] { return std::make_unique<TuningEnvironment>(kb, spec); }, target, [&](const PpoProgress& p) {
          bar.Update(p.episodes_done, p.episodes_total == target ? o.episodes : p.episodes_total,
                     "return " + Fixed(p.mean_episode_return, 1) + "  std " + Fixed(p.policy_std, 3));
        });
    returns.insert(returns.end(), chunk.begin(), chunk.end());
    if (!o.checkpoint.empty()) {
      const nlohmann::json saved = {{"seed", o.seed},
                                    {"knowledge_base_hash", kb.HashHex()},
                                    {"returns", returns},
                                    {"learner", SaveCheckpoint(learner)}};
      WriteFile(o.checkpoint, saved.dump());
    }
  }
  bar.Finish();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const std::vector<double> average = MovingAverage(returns, kMovingAverage);
  nlohmann::json provenance = {
      {"algorithm", "ppo"},
      {"seed", o.seed},
      {"episodes", learner.episodes_done()},
      {"environment",
       {{"agents", spec.arena.agents},
        {"ticks_per_step", spec.ticks_per_step},
        {"max_steps", spec.max_steps},
        {"starts", "uniform within the bounds"}}},
      {"ppo",
       {{"hidden", options.hidden},
        {"gamma", options.gamma},
        {"gae_lambda", options.gae_lambda},
        {"clip", options.clip},
        {"policy_learning_rate", options.policy_learning_rate},
        {"value_learning_rate", options.value_learning_rate},
        {"epochs", options.epochs},
        {"minibatch", options.minibatch},
        {"episodes_per_update", options.episodes_per_update},
        {"initial_log_std", options.initial_log_std}}},
      {"final_moving_average_return", average.empty() ? 0.0 : average.back()},
      {"generated_by", "comotctl policy train --episodes " + std::to_string(o.episodes) + " --seed " + std::to_string(o.seed)}};
  const ComotPolicy policy(learner.policy(), spec.platform, spec.omega_fraction, kb.HashHex(), provenance);
  WriteFile(o.out, policy.ToJson() + "\n");
  const std::string curve = o.curve.empty() ? CurvePathFor(o.out) : o.curve;
  WriteCurve(curve, returns);
  if (json) {
    std::cout << nlohmann::json{{"out", o.out}, {"curve", curve}, {"seconds", seconds}, {"provenance", provenance}}.dump(2)
              << "\n";
    return;
  }
  std::cout << "policy " << o.out << ": PPO, " << learner.episodes_done() << " episodes in " << FormatSeconds(seconds)
            << ", last-" << kMovingAverage << " mean episode return " << Fixed(average.empty() ? 0 : average.back(), 1)
            << "; learning curve " << curve << "\n";
}

struct EvaluateOptions {
  std::string kb, policy, report, figures, curve;
  TunerEvaluationSpec spec;
};

void EvaluatePolicy(const EvaluateOptions& o, bool json) {
  const KnowledgeBase kb = LoadKnowledgeBase(o.kb);
  const ComotPolicy policy = LoadPolicy(o.policy, kb);
  std::vector<TunerFactory> factories = {
      [](uint64_t) { return std::make_unique<UntunedTuner>(); },
      [](uint64_t seed) { return std::make_unique<RandomSearchTuner>(seed); },
      [](uint64_t seed) { return std::make_unique<HillClimbTuner>(seed); },
      [&policy](uint64_t) { return std::make_unique<ComotTuner>(policy); }};
  std::vector<TunerEvaluation> results;
  ProgressBar bar("evaluating", "tuners");
  for (size_t i = 0; i < factories.size(); ++i) {
    bar.Update(static_cast<int64_t>(i), static_cast<int64_t>(factories.size()));
    results.push_back(EvaluateTuner(factories[i], kb, o.spec));
  }
  bar.Update(static_cast<int64_t>(factories.size()), static_cast<int64_t>(factories.size()));
  bar.Finish();

  Table table({"tuner", "success", "mean reward", "sd", "median", "rater-structured windows", "tune p50 ms",
               "tune p99 ms"});
  nlohmann::json out = nlohmann::json::array();
  for (const TunerEvaluation& r : results) {
    table.Add({r.tuner, Fixed(100 * r.success_rate, 1) + " %", Fixed(r.mean_episode_reward, 1),
               Fixed(r.sd_episode_reward, 1), Fixed(r.median_episode_reward, 1),
               Fixed(100 * r.mean_rater_structured, 1) + " %", Fixed(1e3 * r.tune_seconds_p50, 2),
               Fixed(1e3 * r.tune_seconds_p99, 2)});
    out.push_back({{"tuner", r.tuner},
                   {"success_rate", r.success_rate},
                   {"mean_episode_reward", r.mean_episode_reward},
                   {"sd_episode_reward", r.sd_episode_reward},
                   {"median_episode_reward", r.median_episode_reward},
                   {"mean_rater_structured", r.mean_rater_structured},
                   {"tune_seconds_p50", r.tune_seconds_p50},
                   {"tune_seconds_p99", r.tune_seconds_p99}});
  }
  if (!o.report.empty()) {
    const std::filesystem::path figures = o.figures.empty() ? std::filesystem::path(o.report).parent_path() / "figures"
                                                            : std::filesystem::path(o.figures);
    std::filesystem::create_directories(figures);
    std::vector<Bar> bars;
    for (const TunerEvaluation& r : results) {
      bars.push_back({r.tuner, 100 * r.success_rate, Fixed(100 * r.success_rate, 1) + " %"});
    }
    WriteFile((figures / "comot_success.svg").string(),
              BarChart("Success rate after tuning (" + std::to_string(o.spec.starts) + " held-out starts)",
                       "episode reward >= 250 (%)", bars, 100.0));
    const std::string curve_path = o.curve.empty() ? "data/comot_policy.curve.csv" : o.curve;
    std::string curve_note;
    if (std::filesystem::exists(curve_path)) {
      const std::vector<double> returns = ReadCurve(curve_path);
      Series raw{"episode return", "#c6d7ea", {}, returns};
      Series smooth{"moving average (100)", "#1f5f99", {}, MovingAverage(returns, kMovingAverage)};
      for (size_t i = 0; i < returns.size(); ++i) {
        raw.x.push_back(static_cast<double>(i + 1));
        smooth.x.push_back(static_cast<double>(i + 1));
      }
      WriteFile((figures / "comot_learning_curve.svg").string(),
                LineChart("CoMoT (PPO) learning curve", "episode", "return of the 100-step episode", {raw, smooth}));
      curve_note = "![learning curve](" + (std::filesystem::relative(figures, std::filesystem::path(o.report).parent_path()) / "comot_learning_curve.svg").string() + ")\n\n";
    }
    std::ostringstream md;
    md << "# CoMoT evaluation\n\n"
       << "Regenerate with `make comot-report` (`comotctl policy evaluate --report docs/comot.md`).\n\n"
       << "Policy: " << policy.provenance().value("algorithm", "?") << ", "
       << policy.provenance().value("episodes", 0) << " episodes, seed " << policy.provenance().value("seed", 0)
       << ", knowledge base " << policy.knowledge_base_hash() << ".\n\n"
       << "Protocol: " << o.spec.starts << " start configurations drawn uniformly within the boid bounds (seed "
       << o.spec.seed << ", disjoint from training, whose episodes draw from their own streams), a fresh swarm of "
       << o.spec.arena.agents << " boids each. Every tuner gets the same budget of " << o.spec.budget
       << " ten-tick window evaluations on the running swarm; then the chosen configuration is kept fixed for a "
       << o.spec.episode_windows << "-window evaluation episode on the same swarm. Success = cumulative "
       << "reward of that episode >= " << o.spec.success_reward << " (the paper's \"likely collective\" band "
       << "[250, 500]). Rater-structured windows: the share of the episode's windows the built-in rater (local) "
       << "calls structured — ground truth independent of the knowledge base. Tune times are wall time of the "
       << "tuning steps (simulation included) on one core.\n\n"
       << "| tuner | success | mean episode reward | sd | median | rater-structured windows | tune p50 | tune p99 |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (const TunerEvaluation& r : results) {
      md << "| " << r.tuner << " | " << Fixed(100 * r.success_rate, 1) << " % | " << Fixed(r.mean_episode_reward, 1)
         << " | " << Fixed(r.sd_episode_reward, 1) << " | " << Fixed(r.median_episode_reward, 1) << " | "
         << Fixed(100 * r.mean_rater_structured, 1) << " % | " << Fixed(1e3 * r.tune_seconds_p50, 2) << " ms | "
         << Fixed(1e3 * r.tune_seconds_p99, 2) << " ms |\n";
    }
    md << "\n![success rates](" << (std::filesystem::relative(figures, std::filesystem::path(o.report).parent_path()) / "comot_success.svg").string()
       << ")\n\n" << curve_note;
    WriteFile(o.report, md.str());
  }
  if (json) {
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << table.Render();
  }
}

struct TuneOptions {
  std::string preset, params, kb, policy, tuner = "comot";
  int budget = 10;
  int evaluate_windows = 100;
  uint64_t seed = 1;
};

void Tune(const TuneOptions& o, bool json) {
  const PlatformDescription boids = BoidPlatform();
  const SwarmParams start = ResolveParams("boids", o.preset, o.params);
  Require(Validate(boids, start), "configuration");
  const KnowledgeBase kb = LoadKnowledgeBase(o.kb);
  const TunerKind kind = Require(ParseTunerName(o.tuner), "--tuner");
  // Only CoMoT needs the policy file.
  const ComotPolicy policy = kind == TunerKind::kComot ? LoadPolicy(o.policy, kb) : ComotPolicy{};
  const std::unique_ptr<Tuner> tuner = MakeTuner(kind, policy, o.seed);
  BoidSimulator sim({}, start, o.seed);
  BoidWindowEvaluator evaluate(sim, kb);
  const auto started = std::chrono::steady_clock::now();
  const TuneResult result = tuner->Tune(start, boids, o.budget, std::ref(evaluate));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  sim.SetParams(result.chosen);
  Rater rater{RaterConfig{}};
  const EpisodeSummary episode = Summarise(ScoreWindows(sim, kb, rater, o.evaluate_windows, 10));
  const double episode_reward = episode.cumulative_reward;
  const int structured = episode.rater_structured_windows;
  if (json) {
    nlohmann::json trace = nlohmann::json::array();
    for (const TuneStep& s : result.trace) {
      trace.push_back({{"params", ParamsToJson(s.params)}, {"structured_fraction", s.structured_fraction}, {"reward", s.reward}});
    }
    std::cout << nlohmann::json{{"tuner", tuner->name()},
                                {"start", ParamsToJson(start)},
                                {"chosen", ParamsToJson(result.chosen)},
                                {"trace", trace},
                                {"tune_seconds", seconds},
                                {"evaluation_windows", o.evaluate_windows},
                                {"evaluation_reward", episode_reward},
                                {"evaluation_rater_structured_windows", structured}}
                     .dump(2)
              << "\n";
    return;
  }
  std::cout << "start   " << FormatParamAssignments(start) << "\n";
  Table table({"step", "configuration", "kb f", "reward"});
  for (size_t i = 0; i < result.trace.size(); ++i) {
    table.Add({std::to_string(i + 1), FormatParamAssignments(result.trace[i].params), Fixed(result.trace[i].structured_fraction, 3),
               Fixed(result.trace[i].reward, 2)});
  }
  std::cout << table.Render() << "chosen  " << FormatParamAssignments(result.chosen) << "\n"
            << tuner->name() << " tuned in " << Fixed(1e3 * seconds, 1) << " ms (" << result.trace.size()
            << " windows); the following " << o.evaluate_windows << "-window episode scored "
            << Fixed(episode_reward, 1) << " (>= 250 reads as likely collective), rater: " << structured << "/"
            << o.evaluate_windows << " windows structured\n";
}

}  // namespace

void AddPolicyCommands(CLI::App& app, const GlobalOptions& global) {
  CLI::App* policy = app.add_subcommand("policy", "The CoMoT actor-critic tuner: train, evaluate");
  policy->require_subcommand(1);

  auto train = std::make_shared<TrainOptions>();
  CLI::App* train_cmd = policy->add_subcommand("train", "Train the PPO policy on boids; write the policy and its learning curve");
  train_cmd->add_option("--episodes", train->episodes, "Episodes of up to 100 steps")->capture_default_str()->check(CLI::PositiveNumber);
  train_cmd->add_option("--seed", train->seed, "Seed of networks, episodes and minibatches")->capture_default_str();
  train_cmd->add_option("--threads", train->threads, "Rollout workers (0: one per core; the policy does not depend on it)")->capture_default_str();
  train_cmd->add_option("--kb", train->kb, "Knowledge base giving the reward (default: the bundled one)");
  train_cmd->add_option("--out", train->out, "Policy JSON")->required();
  train_cmd->add_option("--curve", train->curve, "Learning-curve CSV (default: beside --out, .curve.csv)");
  train_cmd->add_option("--checkpoint", train->checkpoint, "Write a resumable checkpoint here as training goes");
  train_cmd->add_option("--checkpoint-every", train->checkpoint_every, "Episodes between checkpoints (rounded up to whole updates)");
  train_cmd->add_option("--resume", train->resume, "Continue from this checkpoint (same seed and knowledge base)");
  train_cmd->callback([train, &global] { Train(*train, global.json); });

  auto evaluate = std::make_shared<EvaluateOptions>();
  CLI::App* evaluate_cmd = policy->add_subcommand("evaluate", "Untuned, random search, hill-climbing and CoMoT on held-out starts");
  evaluate_cmd->add_option("--policy", evaluate->policy, "Policy JSON (default: the bundled one)");
  evaluate_cmd->add_option("--kb", evaluate->kb, "Knowledge base JSON (default: the bundled one)");
  evaluate_cmd->add_option("--starts", evaluate->spec.starts, "Held-out start configurations")->capture_default_str()->check(CLI::PositiveNumber);
  evaluate_cmd->add_option("--seed", evaluate->spec.seed, "Seed of the starts and swarms")->capture_default_str();
  evaluate_cmd->add_option("--budget", evaluate->spec.budget, "Window evaluations per tuning")->capture_default_str()->check(CLI::Range(1, 100));
  evaluate_cmd->add_option("--threads", evaluate->spec.threads, "Workers (0: one per core)")->capture_default_str();
  evaluate_cmd->add_option("--report", evaluate->report, "Write a Markdown report with SVG figures here");
  evaluate_cmd->add_option("--figures", evaluate->figures, "Folder for the figures (default: figures/ beside the report)");
  evaluate_cmd->add_option("--curve", evaluate->curve, "Learning-curve CSV for the report (default: data/comot_policy.curve.csv)");
  evaluate_cmd->callback([evaluate, &global] { EvaluatePolicy(*evaluate, global.json); });

  auto tune = std::make_shared<TuneOptions>();
  CLI::App* tune_cmd = app.add_subcommand("tune", "Tune a boid configuration; print the reward trace and the tuned values");
  tune_cmd->add_option("--preset", tune->preset, "Boid preset to start from");
  tune_cmd->add_option("--params", tune->params, "Ws=..,Wa=..,... (over the preset, or all 11 without one)");
  tune_cmd->add_option("--tuner", tune->tuner, "comot, random_search or hill_climb")->capture_default_str()
      ->check(CLI::IsMember(std::vector<std::string>(kTunerNames.begin(), kTunerNames.end())));
  tune_cmd->add_option("--budget", tune->budget, "Window evaluations")->capture_default_str()->check(CLI::Range(1, 100));
  tune_cmd->add_option("--windows", tune->evaluate_windows, "Windows of the evaluation episode after tuning")->capture_default_str()
      ->check(CLI::PositiveNumber);
  tune_cmd->add_option("--seed", tune->seed, "Seed of the swarm (and of the baseline tuners)")->capture_default_str();
  tune_cmd->add_option("--policy", tune->policy, "Policy JSON (default: the bundled one)");
  tune_cmd->add_option("--kb", tune->kb, "Knowledge base JSON (default: the bundled one)");
  tune_cmd->callback([tune, &global] { Tune(*tune, global.json); });
}

}  // namespace comot::cli
