// `comotctl dataset generate|import`: the labelled boid data set and the UCI CSV layout.
#include <fstream>
#include <iostream>

#include "clients/comotctl/cli_support.h"
#include "clients/comotctl/commands.h"
#include "engine/recognition/uci_csv.h"

namespace comot::cli {
namespace {

nlohmann::json Summary(const LabelledDataset& d) {
  return {{"windows", d.windows.size()},
          {"frames_per_window", d.ticks_per_window},
          {"agents", d.agents},
          {"rows", d.rows()},
          {"structured_rows", d.CountLabel(1)},
          {"unstructured_rows", d.CountLabel(0)}};
}

void PrintSummaries(const std::vector<std::pair<std::string, const LabelledDataset*>>& parts, bool json) {
  if (json) {
    nlohmann::json out = nlohmann::json::object();
    for (const auto& [name, d] : parts) out[name] = Summary(*d);
    std::cout << out.dump(2) << "\n";
    return;
  }
  Table table({"part", "windows", "frames/window", "agents", "rows", "structured", "unstructured"});
  for (const auto& [name, d] : parts) {
    table.Add({name, std::to_string(d->windows.size()), std::to_string(d->ticks_per_window),
               std::to_string(d->agents), std::to_string(d->rows()), std::to_string(d->CountLabel(1)),
               std::to_string(d->CountLabel(0))});
  }
  std::cout << table.Render();
}

void WriteCsv(const LabelledDataset& d, const std::string& path) {
  WriteFileWith(path, [&](std::ostream& out) { Require(WriteUciCsv(d, out), path); });
}

}  // namespace

void AddDatasetOptions(CLI::App* command, DatasetOptions& options) {
  command->add_option("--seed", options.seed, "Master seed of the data set")->capture_default_str();
  command->add_option("--rows", options.rows, "Balanced agent-rows over train and test")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  command->add_option("--rater", options.rater, "Labelling rule: local or global")
      ->capture_default_str()
      ->check(CLI::IsMember({"local", "global"}));
  command->add_option("--agents", options.agents, "Boids per swarm (the UCI layout has 200)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  command->add_option("--threads", options.threads, "Worker threads (0: one per core)")->capture_default_str();
}

DatasetSpec ToSpec(const DatasetOptions& options) {
  DatasetSpec spec;
  spec.seed = options.seed;
  spec.target_rows = options.rows;
  spec.rater.kind = *RaterFromName(options.rater);
  spec.arena.agents = options.agents;
  spec.threads = options.threads;
  return spec;
}

GeneratedDataset GenerateWithProgress(const DatasetSpec& spec) {
  ProgressBar bar("generating", "rows");
  GeneratedDataset data =
      Require(GenerateDataset(spec, [&](int64_t rows, int64_t target) { bar.Update(rows, target); }),
              "data set");
  bar.Finish();
  return data;
}

void AddDatasetCommands(CLI::App& app, const GlobalOptions& global) {
  CLI::App* dataset = app.add_subcommand("dataset", "Labelled boid data sets (UCI Swarm Behaviour CSV layout)");
  dataset->require_subcommand(1);

  auto options = std::make_shared<DatasetOptions>();
  auto prefix = std::make_shared<std::string>();
  CLI::App* generate = dataset->add_subcommand("generate", "Simulate, label and balance a data set; write train/test CSVs");
  AddDatasetOptions(generate, *options);
  generate->add_option("--out", *prefix, "Writes PREFIX-train.csv and PREFIX-test.csv")->required();
  generate->callback([options, prefix, &global] {
    if (options->agents != 200) std::cerr << "note: the UCI layout expects 200 agents per row\n";
    const GeneratedDataset data = GenerateWithProgress(ToSpec(*options));
    WriteCsv(data.train, *prefix + "-train.csv");
    WriteCsv(data.test, *prefix + "-test.csv");
    PrintSummaries({{"train", &data.train}, {"test", &data.test}}, global.json);
  });

  auto file = std::make_shared<std::string>();
  auto agents = std::make_shared<int>(200);
  CLI::App* import = dataset->add_subcommand("import", "Validate a UCI-layout CSV and summarise it");
  import->add_option("file", *file, "CSV file")->required();
  import->add_option("--agents", *agents, "Agents per row")->capture_default_str()->check(CLI::PositiveNumber);
  import->callback([file, agents, &global] {
    std::ifstream in(*file);
    if (!in) throw CommandError("cannot open '" + *file + "' for reading");
    const LabelledDataset data = Require(ReadUciCsv(in, *agents), *file);
    PrintSummaries({{*file, &data}}, global.json);
  });
}

}  // namespace comot::cli
