// `comotctl kb train|evaluate|rules`: the decision-tree knowledge base that recognises swarming.
#include <fstream>
#include <iostream>
#include <thread>

#include "clients/comotctl/cli_support.h"
#include "clients/comotctl/commands.h"
#include "engine/recognition/evaluation.h"
#include "engine/recognition/uci_csv.h"

namespace comot::cli {
namespace {

nlohmann::json RaterToJson(const RaterConfig& r) {
  return {{"kind", RaterName(r.kind)},
          {"link_distance", r.link_distance},
          {"min_neighbours", r.min_neighbours},
          {"min_heading_cosine", r.min_heading_cosine},
          {"min_flocking_share", r.min_flocking_share},
          {"min_polarisation", r.min_polarisation},
          {"min_largest_group", r.min_largest_group}};
}

LabelledDataset ReadCsvFile(const std::string& path, int agents) {
  std::ifstream in(path);
  if (!in) throw CommandError("cannot open '" + path + "' for reading");
  return Require(ReadUciCsv(in, agents), path);
}

void PrintEvaluation(const Evaluation& e) {
  Table table({"level", "n", "accuracy", "precision", "recall", "TP", "FP", "TN", "FN"});
  auto add = [&](const std::string& level, const ConfusionMatrix& m) {
    if (m.total() == 0) return;
    table.Add({level, std::to_string(m.total()), Fixed(m.accuracy(), 4), Fixed(m.precision(), 4),
               Fixed(m.recall(), 4), std::to_string(m.true_positive), std::to_string(m.false_positive),
               std::to_string(m.true_negative), std::to_string(m.false_negative)});
  };
  add("agent-row (window label)", e.rows);
  add("agent-row (agent verdict)", e.agent_rows);
  add("window", e.windows);
  add("configuration", e.configurations);
  std::cout << table.Render();
}

struct TrainOptions {
  DatasetOptions dataset;
  std::string view = "recognition";
  std::string target;  // empty: the rater's default for generated data, window labels for CSV
  int leaves = KnowledgeBaseTraining{}.target_leaves;
  std::vector<double> structured_weights = KnowledgeBaseTraining{}.structured_weights;
  CartOptions cart{};
  std::string train_csv, test_csv, out;
};

void Train(const TrainOptions& o, const std::string& command_line, bool json) {
  KnowledgeBaseTraining training;
  training.view = *ViewFromName(o.view);
  const bool from_csv = !o.train_csv.empty();
  training.target = !o.target.empty() ? *TargetFromName(o.target)
                    : from_csv        ? TrainingTarget::kWindow
                                      : DefaultTargetFor(*RaterFromName(o.dataset.rater));
  training.target_leaves = o.leaves;
  training.structured_weights = o.structured_weights;
  training.cart = o.cart;
  LabelledDataset train, test;
  nlohmann::json data_provenance;
  const DatasetSpec spec = ToSpec(o.dataset);
  if (from_csv) {
    train = ReadCsvFile(o.train_csv, o.dataset.agents);
    if (!o.test_csv.empty()) test = ReadCsvFile(o.test_csv, o.dataset.agents);
    data_provenance = {{"source", "csv"}, {"train", o.train_csv}, {"test", o.test_csv}};
  } else {
    GeneratedDataset generated = GenerateWithProgress(spec);
    data_provenance = {{"source", "generated"},
                       {"seed", spec.seed},
                       {"target_rows", spec.target_rows},
                       {"agents", spec.arena.agents},
                       {"arena", {spec.arena.width, spec.arena.height}},
                       {"ticks_per_window", spec.ticks_per_window},
                       {"windows_per_configuration", spec.windows_per_configuration},
                       {"max_start_tick", spec.max_start_tick},
                       {"structured_biased_share", spec.structured_biased_share},
                       {"test_share", spec.test_share},
                       {"configurations_simulated", generated.configurations_simulated},
                       {"windows_structured_before_balancing", generated.windows_structured},
                       {"windows_unstructured_before_balancing", generated.windows_unstructured},
                       {"train_rows", generated.train.rows()},
                       {"test_rows", generated.test.rows()},
                       {"rater", RaterToJson(spec.rater)}};
    train = std::move(generated.train);
    test = std::move(generated.test);
  }
  const auto start = std::chrono::steady_clock::now();
  KnowledgeBase kb = Require(TrainKnowledgeBase(train, training), "training");
  const double train_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json provenance = kb.provenance();
  provenance["generated_by"] = command_line;
  provenance["data"] = data_provenance;
  Evaluation evaluation;
  if (test.rows() > 0) {
    evaluation = Evaluate(kb, test);
    provenance["evaluation"] = {{"held_out", evaluation.ToJson()}};
  }
  kb.set_provenance(provenance);
  WriteFile(o.out, kb.ToJson() + "\n");
  if (json) {
    std::cout << nlohmann::json{{"out", o.out},
                                {"leaves", kb.tree().LeafCount()},
                                {"hash", kb.HashHex()},
                                {"train_seconds", train_seconds},
                                {"provenance", provenance}}
                     .dump(2)
              << "\n";
    return;
  }
  std::cout << "knowledge base " << o.out << ": " << kb.tree().LeafCount() << " rules on the "
            << ViewName(kb.view()) << " view (full tree " << provenance["training"]["full_tree_leaves"]
            << " leaves, structured-row weight " << provenance["training"]["structured_weight"]
            << "), trained on " << train.rows() << " rows in " << Fixed(train_seconds, 1)
            << " s, hash " << kb.HashHex() << "\n";
  if (test.rows() > 0) {
    std::cout << "held-out evaluation (" << test.rows() << " rows):\n";
    PrintEvaluation(evaluation);
  }
}

}  // namespace

void AddKnowledgeBaseCommands(CLI::App& app, const GlobalOptions& global) {
  CLI::App* kb = app.add_subcommand("kb", "Decision-tree knowledge base: train, evaluate, print rules");
  kb->require_subcommand(1);

  auto train = std::make_shared<TrainOptions>();
  CLI::App* train_cmd = kb->add_subcommand(
      "train", "Generate a labelled data set (or read CSVs), train CART, prune, evaluate, write the JSON rules");
  AddDatasetOptions(train_cmd, train->dataset);
  train_cmd->add_option("--view", train->view, "Feature view: recognition, recognition7 or raw12")
      ->capture_default_str()
      ->check(CLI::IsMember({"recognition", "recognition7", "raw12"}));
  train_cmd->add_option("--target", train->target,
                        "Row labels: agent (rater's per-agent verdict) or window; default agent for the "
                        "local rater, window for global and for CSV input")
      ->check(CLI::IsMember({"agent", "window"}));
  train_cmd->add_option("--leaves", train->leaves, "Prune to at most this many rules")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  train_cmd->add_option("--structured-weights", train->structured_weights,
                        "Candidate weights of structured rows; the tree with the best training "
                        "per-window accuracy is kept")
      ->capture_default_str()
      ->delimiter(',');
  train_cmd->add_option("--max-depth", train->cart.max_depth, "Depth limit of the full tree")->capture_default_str();
  train_cmd->add_option("--min-leaf", train->cart.min_samples_leaf, "Minimum rows per leaf")->capture_default_str();
  train_cmd->add_option("--max-bins", train->cart.max_bins, "Candidate thresholds per feature (0: exact)")
      ->capture_default_str();
  train_cmd->add_option("--train-csv", train->train_csv, "Train on this UCI-layout CSV instead of generating");
  train_cmd->add_option("--test-csv", train->test_csv, "Held-out UCI-layout CSV");
  train_cmd->add_option("--out", train->out, "Output JSON")->required();
  train_cmd->callback([train, train_cmd, &global] {
    std::string command_line = "comotctl kb train";
    for (const CLI::Option* option : train_cmd->get_options()) {
      if (option->count() > 0 && option->get_name() != "--out" && option->get_name() != "--help") {
        command_line += " " + option->get_name() + " " + option->as<std::string>();
      }
    }
    train->cart.threads = train->dataset.threads > 0
                              ? train->dataset.threads
                              : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    Train(*train, command_line, global.json);
  });

  auto kb_path = std::make_shared<std::string>();
  auto evaluation_data = std::make_shared<DatasetOptions>();
  evaluation_data->seed = 777;  // not the training seed
  evaluation_data->rows = 1'000'000;
  auto csv = std::make_shared<std::string>();
  CLI::App* evaluate = kb->add_subcommand("evaluate", "Evaluate a knowledge base on fresh generated data or a CSV");
  evaluate->add_option("--kb", *kb_path, "Knowledge base JSON (default: the bundled one)");
  AddDatasetOptions(evaluate, *evaluation_data);
  evaluate->add_option("--csv", *csv, "Evaluate on this UCI-layout CSV instead");
  evaluate->callback([kb_path, evaluation_data, csv, &global] {
    const KnowledgeBase knowledge_base = LoadKnowledgeBase(*kb_path);
    LabelledDataset data;
    if (!csv->empty()) {
      data = ReadCsvFile(*csv, evaluation_data->agents);
    } else {
      GeneratedDataset generated = GenerateWithProgress(ToSpec(*evaluation_data));
      data = std::move(generated.train);
      data.Append(generated.test);
    }
    const Evaluation e = Evaluate(knowledge_base, data);
    if (global.json) {
      std::cout << e.ToJson().dump(2) << "\n";
    } else {
      PrintEvaluation(e);
    }
  });

  auto rules_kb = std::make_shared<std::string>();
  CLI::App* rules = kb->add_subcommand("rules", "Print the if-then rules");
  rules->add_option("--kb", *rules_kb, "Knowledge base JSON (default: the bundled one)");
  rules->callback([rules_kb, &global] {
    const KnowledgeBase knowledge_base = LoadKnowledgeBase(*rules_kb);
    const nlohmann::json json = nlohmann::json::parse(knowledge_base.ToJson());
    if (global.json) {
      std::cout << json.dump(2) << "\n";
      return;
    }
    std::cout << json["rules"].size() << " rules on the " << ViewName(knowledge_base.view())
              << " view, hash " << knowledge_base.HashHex() << "\n";
    int index = 1;
    for (const auto& rule : json["rules"]) {
      std::cout << "R" << index++ << "  support " << rule["support"].get<double>() << ", purity "
                << Fixed(rule["purity"].get<double>(), 3) << ": " << rule["text"].get<std::string>() << "\n";
    }
  });
}

}  // namespace comot::cli
