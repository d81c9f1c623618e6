// `comotctl server platforms list|show|create|behaviours`: LibraryService's platforms and their
// stored behaviours.
#include <map>
#include <memory>

#include "clients/comotctl/server_commands.h"
#include "clients/comotctl/server_values.h"
#include "comot/v1/library.grpc.pb.h"
#include "contract/proto_json.h"

namespace comot::cli {
namespace {

using Stub = v1::LibraryService::Stub;

std::string Arena(const v1::PlatformDescription& d) {
  return Number(d.arena_width()) + " x " + Number(d.arena_height()) + " " + d.length_unit();
}

std::string Tick(const v1::PlatformDescription& d) {
  return d.tick_seconds() > 0 ? Number(d.tick_seconds()) + " s" : "1 step";
}

std::string ActiveVersion(const v1::Platform& p) {
  return p.has_active_library_version() ? std::to_string(p.active_library_version()) : "-";
}

std::string PlatformTable(const v1::ListPlatformsResponse& response) {
  Table table({"platform", "robots", "arena", "tick", "speed unit", "library", "behaviours", "windows", "created"});
  for (const v1::Platform& p : response.platforms()) {
    const v1::PlatformDescription& d = p.description();
    table.Add({d.name(), std::to_string(d.agent_count()), Arena(d), Tick(d), d.speed_unit(), ActiveVersion(p),
               FormatCounts(p.behaviours()), std::to_string(p.window_count()), FormatTimestamp(p.created_at())});
  }
  return table.Render();
}

std::string PlatformDetails(const v1::Platform& p) {
  const v1::PlatformDescription& d = p.description();
  std::string out = d.name() + ": " + std::to_string(d.agent_count()) + " robots, arena " + Arena(d) + ", tick " +
                    Tick(d) + ", speeds in " + d.speed_unit() + "\nactive library version " + ActiveVersion(p) +
                    "; behaviours " + FormatCounts(p.behaviours()) + "; " + std::to_string(p.window_count()) +
                    " telemetry windows; created " + FormatTimestamp(p.created_at()) +
                    "\n\n";
  // SwarmParamBounds lists its intervals in SwarmParams order, so field i bounds kParamNames[i].
  const v1::SwarmParamBounds& bounds = d.bounds();
  Table table({"parameter", "min", "max"});
  for (int i = 0; i < kParamCount; ++i) {
    const auto& interval = static_cast<const v1::ParamBounds&>(
        bounds.GetReflection()->GetMessage(bounds, bounds.GetDescriptor()->field(i)));
    table.Add({std::string(kParamNames[i]), Number(interval.min()), Number(interval.max())});
  }
  return out + table.Render();
}

std::string BehaviourTable(const v1::ListBehavioursResponse& response) {
  Table table({"id", "name", "origin", "label", "windows", "params", "created"});
  for (const v1::Behaviour& b : response.behaviours()) {
    std::string origin = v1::BehaviourOrigin_Name(b.origin());
    origin.erase(0, std::string("BEHAVIOUR_ORIGIN_").size());
    table.Add({std::to_string(b.id()), b.name().empty() ? "-" : b.name(), origin, LabelName(b.label()),
               std::to_string(b.window_count()), FormatProtoParams(b.params()), FormatTimestamp(b.created_at())});
  }
  return table.Render();
}

}  // namespace

void AddServerPlatformCommands(CLI::App& server, const SessionPtr& session) {
  CLI::App* platforms = server.add_subcommand("platforms", "Platforms registered on the server");
  platforms->require_subcommand(1);

  platforms->add_subcommand("list", "Every platform with its active library version and behaviour counts")
      ->callback([session] {
        CallAndPrint(*session, &Stub::ListPlatforms, v1::ListPlatformsRequest{}, PlatformTable);
      });

  auto name = std::make_shared<std::string>();
  CLI::App* show = platforms->add_subcommand("show", "One platform: description, bounds, library, behaviours");
  show->add_option("platform", *name, "Platform name, e.g. pioneer3dx")->required();
  show->callback([session, name] {
    v1::GetPlatformRequest request;
    request.set_platform(*name);
    CallAndPrint(*session, &Stub::GetPlatform, request, PlatformDetails);
  });

  auto file = std::make_shared<std::string>();
  CLI::App* create = platforms->add_subcommand("create", "Register a platform from a PlatformDescription JSON file");
  create->add_option("description", *file,
                     "JSON file in the protobuf mapping of comot.v1.PlatformDescription (name, agentCount, "
                     "arenaWidth, arenaHeight, tickSeconds, lengthUnit, speedUnit, bounds)")
      ->required()
      ->check(CLI::ExistingFile);
  create->callback([session, file] {
    v1::CreatePlatformRequest request;
    const grpc::Status parsed = contract::FromJson(ReadFile(*file), request.mutable_description());
    if (!parsed.ok()) throw CommandError(*file + ": " + parsed.error_message());
    CallAndPrint(*session, &Stub::CreatePlatform, request, PlatformDetails);
  });

  struct BehaviourOptions {
    std::string platform;
    v1::Label label = v1::LABEL_UNLABELLED;
  };
  auto o = std::make_shared<BehaviourOptions>();
  CLI::App* behaviours = platforms->add_subcommand("behaviours", "A platform's stored behaviours (presets, sampled, tuned, telemetry)");
  behaviours->add_option("platform", o->platform, "Platform name")->required();
  CLI::Option* label = behaviours->add_option("--label", o->label, "Only random, collective or unlabelled ones")
      ->transform(CLI::CheckedTransformer(std::map<std::string, v1::Label>{
          {"random", v1::LABEL_RANDOM}, {"collective", v1::LABEL_COLLECTIVE}, {"unlabelled", v1::LABEL_UNLABELLED}}))
      ->option_text("random|collective|unlabelled");
  behaviours->callback([session, o, label] {
    v1::ListBehavioursRequest request;
    request.set_platform(o->platform);
    if (label->count() > 0) request.set_label(o->label);
    const v1::ListBehavioursResponse response = CallAllPages(*session, &Stub::ListBehaviours, request);
    Print(*session, response, [&] { return BehaviourTable(response); });
  });
}

}  // namespace comot::cli
