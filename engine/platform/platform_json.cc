#include "engine/platform/platform_json.h"

#include <cmath>
#include <set>
#include <sstream>

namespace comot {
namespace {

using Json = nlohmann::json;

std::string Format(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// Prefixes an error with where it was found ("platforms[1].").
Status Within(const std::string& where, const Status& status) {
  if (status.ok() || where.empty()) return status;
  return Status::InvalidArgument(where + status.message());
}

Result<const Json*> Member(const Json& object, const std::string& field, const std::string& path) {
  const auto it = object.find(field);
  if (it == object.end()) return Status::InvalidArgument(path + field + " is missing");
  return &*it;
}

Result<double> Number(const Json& object, const std::string& field, const std::string& path) {
  Result<const Json*> member = Member(object, field, path);
  if (!member.ok()) return member.status();
  if (!(*member)->is_number()) return Status::InvalidArgument(path + field + " must be a number");
  return (*member)->get<double>();
}

Result<std::string> Text(const Json& object, const std::string& field, const std::string& path) {
  Result<const Json*> member = Member(object, field, path);
  if (!member.ok()) return member.status();
  if (!(*member)->is_string()) return Status::InvalidArgument(path + field + " must be a string");
  return (*member)->get<std::string>();
}

Result<const Json*> Object(const Json& object, const std::string& field, const std::string& path) {
  Result<const Json*> member = Member(object, field, path);
  if (!member.ok()) return member.status();
  if (!(*member)->is_object()) return Status::InvalidArgument(path + field + " must be an object");
  return member;
}

Status ParseBounds(const Json& bounds, PlatformDescription& platform) {
  std::array<bool, kParamCount> seen{};
  for (const auto& [key, value] : bounds.items()) {
    const std::optional<Param> param = ParamFromName(key);
    if (!param) return Status::InvalidArgument("bounds." + key + " is not one of the 11 parameters");
    const int index = static_cast<int>(*param);
    const std::string field = "bounds." + std::string(kParamNames[index]);
    if (seen[index]) return Status::InvalidArgument(field + " is given twice");
    seen[index] = true;
    if (!value.is_object()) return Status::InvalidArgument(field + " must be an object");
    Result<double> min = Number(value, "min", field + ".");
    if (!min.ok()) return min.status();
    Result<double> max = Number(value, "max", field + ".");
    if (!max.ok()) return max.status();
    platform.bounds[index] = {*min, *max};
  }
  for (int i = 0; i < kParamCount; ++i) {
    if (!seen[i]) return Status::InvalidArgument("bounds." + std::string(kParamNames[i]) + " is missing");
  }
  return Status::Ok();
}

Result<PlatformDescription> ParseDescription(const Json& value) {
  if (!value.is_object()) return Status::InvalidArgument("a platform description must be a JSON object");
  PlatformDescription platform;
  Result<std::string> name = Text(value, "name", "");
  if (!name.ok()) return name.status();
  platform.name = *name;

  Result<double> agents = Number(value, "agent_count", "");
  if (!agents.ok()) return agents.status();
  if (!value["agent_count"].is_number_integer()) return Status::InvalidArgument("agent_count must be an integer");
  if (*agents < 1 || *agents > 1e9) {
    return Status::InvalidArgument("agent_count must be at least 1, got " + Format(*agents));
  }
  platform.agent_count = static_cast<int>(*agents);

  Result<const Json*> arena = Object(value, "arena", "");
  if (!arena.ok()) return arena.status();
  Result<double> width = Number(**arena, "width", "arena.");
  if (!width.ok()) return width.status();
  Result<double> height = Number(**arena, "height", "arena.");
  if (!height.ok()) return height.status();
  platform.arena_width = *width;
  platform.arena_height = *height;

  Result<double> tick = Number(value, "tick_seconds", "");
  if (!tick.ok()) return tick.status();
  platform.tick_seconds = *tick;

  Result<const Json*> units = Object(value, "units", "");
  if (!units.ok()) return units.status();
  Result<std::string> length = Text(**units, "length", "units.");
  if (!length.ok()) return length.status();
  Result<std::string> speed = Text(**units, "speed", "units.");
  if (!speed.ok()) return speed.status();
  platform.length_unit = *length;
  platform.speed_unit = *speed;

  Result<const Json*> bounds = Object(value, "bounds", "");
  if (!bounds.ok()) return bounds.status();
  COMOT_RETURN_IF_ERROR(ParseBounds(**bounds, platform));
  COMOT_RETURN_IF_ERROR(ValidatePlatformDescription(platform));
  return platform;
}

}  // namespace

Status ValidatePlatformDescription(const PlatformDescription& platform) {
  COMOT_RETURN_IF_ERROR(ValidatePlatformName("name", platform.name));
  if (platform.agent_count < 1) {
    return Status::InvalidArgument("agent_count must be at least 1, got " + std::to_string(platform.agent_count));
  }
  if (!std::isfinite(platform.arena_width) || platform.arena_width <= 0) {
    return Status::InvalidArgument("arena.width must be positive and finite, got " + Format(platform.arena_width));
  }
  if (!std::isfinite(platform.arena_height) || platform.arena_height <= 0) {
    return Status::InvalidArgument("arena.height must be positive and finite, got " + Format(platform.arena_height));
  }
  if (!std::isfinite(platform.tick_seconds) || platform.tick_seconds < 0) {
    return Status::InvalidArgument("tick_seconds must be finite and not negative, got " +
                                   Format(platform.tick_seconds));
  }
  if (platform.length_unit.empty()) return Status::InvalidArgument("units.length must not be empty");
  if (platform.speed_unit.empty()) return Status::InvalidArgument("units.speed must not be empty");
  for (int i = 0; i < kParamCount; ++i) {
    const ParamBounds& b = platform.bounds[i];
    const std::string path = "bounds." + std::string(kParamNames[i]);
    if (!std::isfinite(b.min)) return Status::InvalidArgument(path + ".min is not a finite number");
    if (!std::isfinite(b.max)) return Status::InvalidArgument(path + ".max is not a finite number");
    if (b.min > b.max) {
      return Status::InvalidArgument(path + ": min " + Format(b.min) + " exceeds max " + Format(b.max));
    }
  }
  return Status::Ok();
}

nlohmann::ordered_json PlatformToJson(const PlatformDescription& platform) {
  nlohmann::ordered_json bounds = nlohmann::ordered_json::object();
  for (int i = 0; i < kParamCount; ++i) {
    bounds[std::string(kParamNames[i])] = {{"min", platform.bounds[i].min}, {"max", platform.bounds[i].max}};
  }
  return {{"name", platform.name},
          {"agent_count", platform.agent_count},
          {"arena", {{"width", platform.arena_width}, {"height", platform.arena_height}}},
          {"tick_seconds", platform.tick_seconds},
          {"units", {{"length", platform.length_unit}, {"speed", platform.speed_unit}}},
          {"bounds", std::move(bounds)}};
}

std::string PlatformToJsonText(const PlatformDescription& platform) { return PlatformToJson(platform).dump(); }

Result<PlatformDescription> PlatformFromJson(const nlohmann::json& value) { return ParseDescription(value); }

Result<PlatformDescription> PlatformFromJsonText(std::string_view text) {
  const Json value = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) return Status::InvalidArgument("platform description is not valid JSON");
  return ParseDescription(value);
}

Result<std::vector<PlatformDescription>> ParsePlatforms(std::string_view text) {
  const Json doc = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.is_object() || !doc.contains("platforms") || !doc["platforms"].is_array()) {
    return Status::InvalidArgument("platforms: expected a JSON object with a 'platforms' array");
  }
  std::vector<PlatformDescription> platforms;
  std::set<std::string> names;
  for (size_t i = 0; i < doc["platforms"].size(); ++i) {
    const std::string where = "platforms[" + std::to_string(i) + "].";
    Result<PlatformDescription> platform = ParseDescription(doc["platforms"][i]);
    if (!platform.ok()) return Within(where, platform.status());
    if (!names.insert(platform->name).second) {
      return Status::InvalidArgument(where + "name '" + platform->name + "' is given twice");
    }
    platforms.push_back(std::move(*platform));
  }
  return platforms;
}

nlohmann::ordered_json SwarmParamsToJson(const SwarmParams& params) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (int i = 0; i < kParamCount; ++i) out[std::string(kParamNames[i])] = params.values[i];
  return out;
}

}  // namespace comot
