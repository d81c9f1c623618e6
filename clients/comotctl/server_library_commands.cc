// `comotctl server library versions|show|rebuild|grow|rollback|export|import|history`: a platform's
// transfer library on the server — its immutable versions, the active one, and growth.
#include <memory>

#include "clients/comotctl/server_commands.h"
#include "clients/comotctl/server_values.h"
#include "comot/v1/library.grpc.pb.h"

namespace comot::cli {
namespace {

using Stub = v1::LibraryService::Stub;

void AddPlatformOption(CLI::App* command, std::string& platform) {
  command->add_option("--platform", platform, "Platform name, e.g. pioneer3dx")->required();
}

// One version of a platform's library; 0 is the active one.
struct VersionChoice {
  std::string platform;
  int64_t version = 0;
};

// --platform and an optional --version.
void AddVersionChoice(CLI::App* command, VersionChoice& choice) {
  AddPlatformOption(command, choice.platform);
  command->add_option("--version", choice.version, "Library version (default: the active one)")
      ->check(CLI::PositiveNumber);
}

// The get, set-active and export requests name these fields alike; version 0 stays unset, which the
// server reads as the active one.
template <typename Request>
void SetVersionChoice(const VersionChoice& choice, Request& request) {
  request.set_platform(choice.platform);
  if (choice.version > 0) request.set_version(choice.version);
}

// How a version is built; empty flags leave the choice to the server (its defaults are robust,
// recognition, same_name, class_balanced).
struct BuildFlags {
  std::string mode, view, selection, balance, configuration;
};

void AddBuildFlags(CLI::App* command, BuildFlags& f) {
  command->add_option("--mode", f.mode, "paper (Eq. 3) or robust (location and scale, clamped)")
      ->check(CLI::IsMember({"paper", "robust"}));
  command->add_option("--view", f.view, "Temporal features: recognition or raw12 (the server's knowledge base reads those)")
      ->check(CLI::IsMember({"recognition", "raw12"}));
  command->add_option("--selection", f.selection, "Similar feature S': same_name, min_kld or max_kld")
      ->check(CLI::IsMember({"same_name", "min_kld", "max_kld"}));
  command->add_option("--balance", f.balance, "Class share of the boid statistics: class_balanced or robot_share")
      ->check(CLI::IsMember({"class_balanced", "robot_share"}));
  command
      ->add_option("--configuration", f.configuration,
                   "How tuned configurations come back to the robot: grounded (server default), algorithm1 or bounds")
      ->check(CLI::IsMember({"grounded", "algorithm1", "bounds"}));
}

// RebuildLibraryRequest and GrowLibraryRequest name these fields alike.
template <typename Request>
void SetBuildFlags(const BuildFlags& f, Request& request) {
  request.set_mode(f.mode);
  request.set_view(f.view);
  request.set_selection(f.selection);
  request.set_balance(f.balance);
  request.set_configuration(f.configuration);
}

std::string VersionLine(const v1::LibraryVersion& v) {
  return v.platform() + " library version " + std::to_string(v.version()) + (v.active() ? " (active)" : "") + ": " +
         v.origin() + ", " + v.mode() + " mode, " + v.view() + " view, " + v.selection() + " selection, " +
         v.balance() + " source, " + v.configuration() + " configuration; " + FormatCounts(v.counts()) + ", " + std::to_string(v.window_count()) +
         " windows, " + std::to_string(v.metrics().robot_rows()) + " robot rows, built in " +
         Fixed(v.metrics().build_seconds(), 3) + " s\n";
}

std::string MappingTable(const std::string& title,
                         const google::protobuf::RepeatedPtrField<v1::FeatureMapping>& mappings) {
  if (mappings.empty()) return "";
  Table table({"feature", "S'", "KLD", "target mean", "target sd", "source mean", "source sd", "note"});
  for (const v1::FeatureMapping& m : mappings) {
    table.Add({m.target_feature(), m.source_feature(), Fixed(m.kld(), 3), Number(m.target().mean()),
               Number(m.target().sd()), Number(m.source().mean()), Number(m.source().sd()),
               m.degenerate() ? "degenerate: maps to the source mean" : ""});
  }
  return "\n" + title + "\n" + table.Render();
}

std::string VersionDetails(const v1::LibraryVersion& v) {
  return VersionLine(v) + "created " + FormatTimestamp(v.created_at()) +
         (v.job_id().empty() ? "" : " by job " + v.job_id()) + "; boid statistics " + v.source_statistics_id() +
         " (structured share " + Fixed(v.source_structured_share(), 2) + "); mean KLD parameters " +
         Fixed(v.metrics().mean_parameter_kld(), 3) + ", features " + Fixed(v.metrics().mean_feature_kld(), 3) +
         "\n" + MappingTable("robot -> boid parameters", v.robot_to_boid().parameters()) +
         MappingTable("robot -> boid temporal features", v.robot_to_boid().features()) +
         MappingTable("boid -> robot parameters", v.boid_to_robot().parameters()) +
         MappingTable("boid -> robot temporal features", v.boid_to_robot().features());
}

std::string VersionsTable(const v1::ListLibraryVersionsResponse& response) {
  Table table({"version", "active", "origin", "created", "mode", "view", "selection", "balance", "configuration",
               "behaviours", "windows", "job"});
  for (const v1::LibraryVersion& v : response.versions()) {
    table.Add({std::to_string(v.version()), v.active() ? "*" : "", v.origin(), FormatTimestamp(v.created_at()),
               v.mode(), v.view(), v.selection(), v.balance(), v.configuration(), FormatCounts(v.counts()),
               std::to_string(v.window_count()), v.job_id().empty() ? "-" : v.job_id()});
  }
  return table.Render();
}

std::string HistoryTable(const v1::GetGrowthHistoryResponse& response) {
  Table table({"index", "iteration", "created", "version", "start behaviour", "tuned behaviour", "ground truth",
               "library f", "label", "behaviours", "tuned params"});
  for (const v1::GrowthStep& s : response.steps()) {
    // The ground truth is the verdict, the library's f only its opinion (issue 12), so both are shown.
    const std::string ground_truth = s.has_ground_truth_share() ? Fixed(s.ground_truth_share(), 2) : "unverified";
    table.Add({std::to_string(s.index()), std::to_string(s.iteration()), FormatTimestamp(s.created_at()),
               std::to_string(s.library_version()), s.explored() ? "uniform draw" : std::to_string(s.start_behaviour_id()),
               std::to_string(s.tuned_behaviour_id()), ground_truth, Fixed(s.library_structured_fraction(), 2),
               LabelName(s.label()), FormatCounts(s.counts()), FormatProtoParams(s.tuned_params())});
  }
  return table.Render();
}

void AddVersionsCommand(CLI::App* library, const SessionPtr& session) {
  auto platform = std::make_shared<std::string>();
  CLI::App* versions = library->add_subcommand("versions", "The platform's library versions, newest first");
  AddPlatformOption(versions, *platform);
  versions->callback([session, platform] {
    v1::ListLibraryVersionsRequest request;
    request.set_platform(*platform);
    const v1::ListLibraryVersionsResponse response = CallAllPages(*session, &Stub::ListLibraryVersions, request);
    Print(*session, response, [&] { return VersionsTable(response); });
  });
}

void AddShowCommand(CLI::App* library, const SessionPtr& session) {
  auto o = std::make_shared<VersionChoice>();
  CLI::App* show = library->add_subcommand("show", "One version with its mappings (the active one by default)");
  AddVersionChoice(show, *o);
  show->callback([session, o] {
    v1::GetLibraryVersionRequest request;
    SetVersionChoice(*o, request);
    CallAndPrint(*session, &Stub::GetLibraryVersion, request, VersionDetails);
  });
}

void AddRebuildCommand(CLI::App* library, const SessionPtr& session) {
  struct RebuildOptions {
    std::string platform;
    BuildFlags build;
    bool activate = false;
  };
  auto o = std::make_shared<RebuildOptions>();
  CLI::App* rebuild = library->add_subcommand("rebuild", "Build a new version in one shot from the stored behaviours and windows");
  AddPlatformOption(rebuild, o->platform);
  AddBuildFlags(rebuild, o->build);
  rebuild->add_flag("--activate", o->activate, "Make the new version the active one");
  rebuild->callback([session, o] {
    v1::RebuildLibraryRequest request;
    request.set_platform(o->platform);
    SetBuildFlags(o->build, request);
    request.set_activate(o->activate);
    CallAndPrint(*session, &Stub::RebuildLibrary, request, VersionLine);
  });
}

void AddGrowCommand(CLI::App* library, const SessionPtr& session) {
  struct GrowOptions {
    std::string platform;
    // Numbers left 0 take the server's defaults.
    uint32_t initial_random = 0, max_steps = 0, tune_budget = 0;
    double run_seconds = 0;
    uint64_t seed = 0;
    std::string verification;
    BuildFlags build;
    bool watch = false;
  };
  auto o = std::make_shared<GrowOptions>();
  CLI::App* grow = library->add_subcommand(
      "grow", "Start iterative growth as a background job (needs a connected gateway of the platform)");
  AddPlatformOption(grow, o->platform);
  grow->add_option("--initial-random", o->initial_random, "Random behaviours to draw within the bounds and run before growing, besides the stored ones (default 0)");
  grow->add_option("--max-steps", o->max_steps, "Stop after this many growth steps (server default 50)");
  grow->add_option("--tune-budget", o->tune_budget, "Tuning budget per step, in boid windows (server default 10)");
  grow->add_option("--run-seconds", o->run_seconds, "Robot seconds per behaviour run, drawn or tuned (server default 60)")
      ->check(CLI::NonNegativeNumber);
  grow->add_option("--seed", o->seed, "Seed of the random behaviours and of tuning");
  grow->add_option("--verification", o->verification,
                   "How tuned behaviours are judged: ground_truth (server default: on the robots, by the platform's "
                   "collective criteria) or none (the paper's loop: all added as collective)")
      ->check(CLI::IsMember({"ground_truth", "none"}));
  AddBuildFlags(grow, o->build);
  grow->add_flag("--watch", o->watch, "Watch the job until it ends (exit codes as `jobs watch`)");
  grow->callback([session, o] {
    v1::GrowLibraryRequest request;
    request.set_platform(o->platform);
    request.set_initial_random_behaviours(o->initial_random);
    request.set_max_steps(o->max_steps);
    request.set_tune_budget(o->tune_budget);
    request.set_run_seconds(o->run_seconds);
    request.set_seed(o->seed);
    request.set_verification(o->verification);
    SetBuildFlags(o->build, request);
    const v1::Job job = Call(*session, &Stub::GrowLibrary, request);
    Print(*session, job, [&] { return "started growth job " + job.id() + " on " + job.platform() + "\n"; });
    if (o->watch) WatchJob(*session, job.id());
  });
}

void AddRollbackCommand(CLI::App* library, const SessionPtr& session) {
  auto o = std::make_shared<VersionChoice>();
  CLI::App* rollback = library->add_subcommand("rollback", "Make an existing version the active one (back or forward)");
  AddPlatformOption(rollback, o->platform);
  rollback->add_option("version", o->version, "The version to activate")->required()->check(CLI::PositiveNumber);
  rollback->callback([session, o] {
    v1::SetActiveVersionRequest request;
    SetVersionChoice(*o, request);
    CallAndPrint(*session, &Stub::SetActiveVersion, request, [](const v1::SetActiveVersionResponse& r) {
      return r.active().platform() + ": active library version " + std::to_string(r.active().version()) + " (was " +
             (r.has_previous_version() ? std::to_string(r.previous_version()) : "none") + ")\n";
    });
  });
}

void AddExportCommand(CLI::App* library, const SessionPtr& session) {
  struct ExportOptions {
    VersionChoice which;
    std::string out;
  };
  auto o = std::make_shared<ExportOptions>();
  CLI::App* exported = library->add_subcommand("export", "Write a version as a self-contained JSON document (for import)");
  AddVersionChoice(exported, o->which);
  exported->add_option("--out", o->out, "File to write")->required();
  exported->callback([session, o] {
    v1::ExportLibraryRequest request;
    SetVersionChoice(o->which, request);
    v1::ExportLibraryResponse response = Call(*session, &Stub::ExportLibrary, request);
    WriteFile(o->out, response.library_json());
    const size_t bytes = response.library_json().size();
    // The document went to --out; --json reports which one it was, not the document again.
    response.clear_library_json();
    Print(*session, response, [&] {
      return "exported " + response.platform() + " library version " + std::to_string(response.version()) + " -> " +
             o->out + " (" + std::to_string(bytes) + " bytes)\n";
    });
  });
}

void AddImportCommand(CLI::App* library, const SessionPtr& session) {
  struct ImportOptions {
    std::string platform, file;
    bool activate = false;
  };
  auto o = std::make_shared<ImportOptions>();
  CLI::App* imported = library->add_subcommand("import", "Store an exported document as a new version of the platform");
  AddPlatformOption(imported, o->platform);
  imported->add_option("file", o->file, "A document written by `library export`")->required()->check(CLI::ExistingFile);
  imported->add_flag("--activate", o->activate, "Make the imported version the active one");
  imported->callback([session, o] {
    v1::ImportLibraryRequest request;
    request.set_platform(o->platform);
    request.set_library_json(ReadFile(o->file));
    request.set_activate(o->activate);
    CallAndPrint(*session, &Stub::ImportLibrary, request, VersionLine);
  });
}

void AddHistoryCommand(CLI::App* library, const SessionPtr& session) {
  auto platform = std::make_shared<std::string>();
  CLI::App* history = library->add_subcommand("history", "The platform's growth steps, oldest first");
  AddPlatformOption(history, *platform);
  history->callback([session, platform] {
    v1::GetGrowthHistoryRequest request;
    request.set_platform(*platform);
    CallAndPrint(*session, &Stub::GetGrowthHistory, request, HistoryTable);
  });
}

}  // namespace

void AddServerLibraryCommands(CLI::App& server, const SessionPtr& session) {
  CLI::App* library = server.add_subcommand("library", "A platform's transfer library on the server: versions, builds, growth");
  library->require_subcommand(1);
  AddVersionsCommand(library, session);
  AddShowCommand(library, session);
  AddRebuildCommand(library, session);
  AddGrowCommand(library, session);
  AddRollbackCommand(library, session);
  AddExportCommand(library, session);
  AddImportCommand(library, session);
  AddHistoryCommand(library, session);
}

}  // namespace comot::cli
