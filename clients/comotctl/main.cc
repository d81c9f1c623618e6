// comotctl: the command line of comot — data sets, knowledge bases, simulation, tuning.
#include <iostream>

#include "clients/comotctl/cli_support.h"
#include "clients/comotctl/commands.h"

namespace {
constexpr int kUsageExitCode = 2;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"comotctl: automatic collective-motion tuning (comot) command line"};
  app.require_subcommand(1);
  comot::cli::GlobalOptions global;
  app.add_flag("--json", global.json, "Print machine-readable JSON instead of tables");
  comot::cli::AddDatasetCommands(app, global);
  comot::cli::AddKnowledgeBaseCommands(app, global);
  comot::cli::AddSimulateCommands(app, global);
  comot::cli::AddPolicyCommands(app, global);
  comot::cli::AddPlatformCommands(app, global);
  comot::cli::AddTransferCommands(app, global);
  comot::cli::AddPaperCommands(app, global);
  comot::cli::AddOutcomeCommands(app, global);
  comot::cli::AddServerCommands(app, global);
  comot::cli::AddSpheroCommands(app, global);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // CLI11's own codes (105, 106, ...) are not comotctl's: every usage error exits 2, as the
    // documented exit codes say; --help stays 0.
    return app.exit(e) == 0 ? 0 : kUsageExitCode;
  } catch (const comot::cli::CommandError& e) {
    std::cerr << "comotctl: " << e.what() << "\n";
    return e.exit_code();
  }
  return 0;
}
