#include "clients/comotctl/server_configuration.h"

#include <functional>

#include "clients/comotctl/server_values.h"
#include "comot/v1/library.grpc.pb.h"
#include "contract/types_conversion.h"
#include "engine/platform/presets.h"

namespace comot::cli {
namespace {

v1::SwarmParams WireParams(const SwarmParams& params) {
  v1::SwarmParams out;
  contract::ToProto(params, &out);
  return out;
}

v1::Behaviour FindBehaviour(ServerSession& session, const std::string& platform,
                            const std::function<bool(const v1::Behaviour&)>& wanted, const std::string& what) {
  v1::ListBehavioursRequest request;
  request.set_platform(platform);
  const v1::ListBehavioursResponse all = CallAllPages(session, &v1::LibraryService::Stub::ListBehaviours, request);
  std::string named;
  for (const v1::Behaviour& behaviour : all.behaviours()) {
    if (wanted(behaviour)) return behaviour;
    if (!behaviour.name().empty()) named += (named.empty() ? "" : ", ") + behaviour.name();
  }
  throw CommandError("platform " + platform + " has no " + what + " (named behaviours: " +
                         (named.empty() ? "none" : named) + ")",
                     contract::exit_code::kNotFound);
}

}  // namespace

void AddConfigurationFlags(CLI::App* command, ConfigurationFlags& flags) {
  CLI::Option* id = command->add_option("--behaviour-id", flags.behaviour_id, "A stored behaviour of the platform")
                        ->check(CLI::PositiveNumber);
  CLI::Option* preset =
      command->add_option("--preset", flags.preset, "A named behaviour of the platform on the server, e.g. PC1");
  CLI::Option* params = command->add_option(
      "--params", flags.params, "Name=value,... over --preset (or all 11 parameters without one)");
  id->excludes(preset)->excludes(params);
}

ResolvedConfiguration ResolveConfiguration(ServerSession& session, const std::string& platform,
                                           const ConfigurationFlags& flags) {
  if (flags.behaviour_id != 0) {
    const v1::Behaviour behaviour =
        FindBehaviour(session, platform, [&](const v1::Behaviour& b) { return b.id() == flags.behaviour_id; },
                      "behaviour " + std::to_string(flags.behaviour_id));
    return {behaviour.id(), behaviour.params()};
  }
  if (!flags.preset.empty()) {
    const v1::Behaviour behaviour =
        FindBehaviour(session, platform, [&](const v1::Behaviour& b) { return b.name() == flags.preset; },
                      "behaviour named '" + flags.preset + "'");
    if (flags.params.empty()) return {behaviour.id(), behaviour.params()};
    const SwarmParams stored = Require(contract::ParamsFromProto(behaviour.params(), "params"), "the server's behaviour");
    return {std::nullopt, WireParams(Require(ParseParamAssignments(flags.params, stored), "--params"))};
  }
  if (flags.params.empty()) {
    throw CommandError("give a configuration: --behaviour-id N, --preset NAME and/or --params Ws=...,Wa=...", 2);
  }
  // Without a preset ResolveParams insists on all 11 parameters, so none is silently zero.
  return {std::nullopt, WireParams(ResolveParams(platform, "", flags.params))};
}

}  // namespace comot::cli
