// The subcommand groups of comotctl; each registers its commands on the app. A command's callback
// throws CommandError on failure.
#pragma once

#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "engine/recognition/dataset_generator.h"

namespace comot::cli {

// Global flags every command may read.
struct GlobalOptions {
  bool json = false;
};

// Options that describe a generated data set, shared by `dataset generate` and `kb train`.
struct DatasetOptions {
  uint64_t seed = DatasetSpec{}.seed;
  int64_t rows = DatasetSpec{}.target_rows;
  std::string rater = "local";
  int agents = 200;
  int threads = 0;
};
void AddDatasetOptions(CLI::App* command, DatasetOptions& options);
DatasetSpec ToSpec(const DatasetOptions& options);
GeneratedDataset GenerateWithProgress(const DatasetSpec& spec);

void AddDatasetCommands(CLI::App& app, const GlobalOptions& global);
void AddKnowledgeBaseCommands(CLI::App& app, const GlobalOptions& global);
void AddSimulateCommands(CLI::App& app, const GlobalOptions& global);
void AddPolicyCommands(CLI::App& app, const GlobalOptions& global);
void AddPlatformCommands(CLI::App& app, const GlobalOptions& global);
void AddTransferCommands(CLI::App& app, const GlobalOptions& global);
void AddPaperCommands(CLI::App& app, const GlobalOptions& global);
void AddOutcomeCommands(CLI::App& app, const GlobalOptions& global);
void AddServerCommands(CLI::App& app, const GlobalOptions& global);
void AddSpheroCommands(CLI::App& app, const GlobalOptions& global);

}  // namespace comot::cli
