// Which configuration a server command means: a stored behaviour by id, a named behaviour of the
// platform on the server (its presets, e.g. PC1) with optional overrides, or all 11 parameters.
// Presets are looked up on the server rather than in comotctl's bundled list, so platforms created
// on the server work the same as the seeded ones.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "clients/comotctl/server_call.h"
#include "comot/v1/types.pb.h"

namespace comot::cli {

struct ConfigurationFlags {
  int64_t behaviour_id = 0;  // 0: not given (0 is never a behaviour id)
  std::string preset;
  std::string params;
};

// --behaviour-id N | --preset NAME [--params Name=value,...] | --params (all 11).
void AddConfigurationFlags(CLI::App* command, ConfigurationFlags& flags);

struct ResolvedConfiguration {
  // Set when the flags name a stored behaviour as it is (no --params overrides).
  std::optional<int64_t> behaviour_id;
  v1::SwarmParams params;
};

// Looks the behaviour up on the server when the flags name one; NOT_FOUND-class CommandError when
// the platform has no such behaviour, exit code 2 when no configuration was given.
ResolvedConfiguration ResolveConfiguration(ServerSession& session, const std::string& platform,
                                           const ConfigurationFlags& flags);

}  // namespace comot::cli
