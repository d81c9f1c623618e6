// `comotctl server tune`: TuningService.Tune — CoMoT, or a baseline, through the platform's transfer
// library on the server, no robots in the loop. (The offline `comotctl tune` tunes boids locally.)
#include <memory>

#include "clients/comotctl/server_commands.h"
#include "clients/comotctl/server_configuration.h"
#include "clients/comotctl/server_telemetry.h"
#include "clients/comotctl/server_values.h"
#include "comot/v1/tuning.grpc.pb.h"
#include "contract/types_conversion.h"

namespace comot::cli {
namespace {

struct TuneOptions {
  std::string platform;
  ConfigurationFlags configuration;
  uint32_t budget = 0;
  uint64_t seed = 0;
  int64_t library_version = 0;
  std::string tuner;  // the server's default when empty
  std::string recent_frames_csv;
};

std::string TuneReport(const TuneOptions& o, const v1::TuneRequest& request, const v1::TuneResponse& r) {
  std::vector<std::string> header = {"configuration"};
  for (std::string_view name : kParamNames) header.emplace_back(name);
  Table table(header);
  const auto add = [&table](const std::string& name, const v1::SwarmParams& params) {
    std::vector<std::string> row = {name};
    const SwarmParams values = Require(contract::ParamsFromProto(params, "params"), "the server's " + name);
    for (double value : values.values) row.push_back(Number(value));
    table.Add(row);
  };
  add("robot start", request.current_params());
  add("boid start", r.boid_start_params());
  add("boid tuned", r.boid_params());
  add("robot tuned", r.robot_params());
  std::string trace;
  for (double reward : r.reward_trace()) trace += (trace.empty() ? "" : " ") + Fixed(reward, 2);
  return o.platform + " tuned by " + r.tuner() + " through library version " + std::to_string(r.library_version()) +
         " in " + Fixed(1000.0 * r.seconds(), 0) + " ms (" + std::to_string(r.steps()) + " steps)\n\n" +
         table.Render() + "\nreward trace: " + trace + "\n";
}

}  // namespace

void AddServerTuneCommand(CLI::App& server, const SessionPtr& session) {
  auto o = std::make_shared<TuneOptions>();
  CLI::App* tune = server.add_subcommand(
      "tune", "Tune a robot configuration on the server through the platform's library (TuningService.Tune)");
  tune->add_option("--platform", o->platform, "Platform name, e.g. pioneer3dx")->required();
  AddConfigurationFlags(tune, o->configuration);
  CLI::Option* budget = tune->add_option("--budget", o->budget, "Tuning steps (ten-tick boid windows), 1-100 (server default 10)")
                            ->check(CLI::Range(1, 100));
  CLI::Option* seed = tune->add_option("--seed", o->seed, "Seed of the boid swarm (server default: a fixed one)");
  tune->add_option("--library-version", o->library_version, "Map through this version (default: the active one)")
      ->check(CLI::PositiveNumber);
  // Which tuners a server offers is the server's business; it names the ones it has when refusing.
  tune->add_option("--tuner", o->tuner, "comot (server default), or a baseline: random_search, hill_climb");
  tune->add_option("--recent-frames", o->recent_frames_csv,
                   std::string("Trajectory CSV (") + kTrajectoryCsvHeader +
                       ") the robots produced under the configuration; seeds the first observation")
      ->check(CLI::ExistingFile);
  tune->callback([session, o, budget, seed] {
    v1::TuneRequest request;
    request.set_platform(o->platform);
    *request.mutable_current_params() = ResolveConfiguration(*session, o->platform, o->configuration).params;
    if (budget->count() > 0) request.set_budget(o->budget);
    if (seed->count() > 0) request.set_seed(o->seed);
    if (o->library_version > 0) request.set_library_version(o->library_version);
    if (!o->tuner.empty()) request.set_tuner(o->tuner);
    if (!o->recent_frames_csv.empty()) {
      for (v1::Frame& frame : Require(ParseTrajectoryCsv(ReadFile(o->recent_frames_csv)), o->recent_frames_csv)) {
        *request.add_recent_frames() = std::move(frame);
      }
    }
    CallAndPrint(*session, &v1::TuningService::Stub::Tune, request,
                 [&](const v1::TuneResponse& response) { return TuneReport(*o, request, response); });
  });
}

}  // namespace comot::cli
