#include "engine/platform/platform_json.h"

#include <cmath>
#include <set>
#include <utility>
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

// Reads the optional object `name` into `out`, field by field from `fields`: all or none.
template <typename T, size_t N>
Status ParseOptionalNumbers(const Json& value, const std::string& name,
                            const std::array<NamedField<T>, N>& fields, T& out) {
  const auto it = value.find(name);
  if (it == value.end()) return Status::Ok();
  if (!it->is_object()) return Status::InvalidArgument(name + " must be an object");
  for (const auto& [field, member] : fields) {
    Result<double> number = Number(*it, std::string(field), name + ".");
    if (!number.ok()) return number.status();
    out.*member = *number;
  }
  return Status::Ok();
}

template <typename T, size_t N>
nlohmann::ordered_json NumbersToJson(const std::array<NamedField<T>, N>& fields, const T& in) {
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (const auto& [field, member] : fields) out[std::string(field)] = in.*member;
  return out;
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
  COMOT_RETURN_IF_ERROR(ParseOptionalNumbers(value, "physics", kRobotPhysicsFields, platform.physics));
  COMOT_RETURN_IF_ERROR(ParseOptionalNumbers(value, "collective", kCollectiveCriteriaFields, platform.collective));
  COMOT_RETURN_IF_ERROR(ValidatePlatformDescription(platform));
  return platform;
}

Status NotNegative(const std::string& field, double value) {
  if (std::isfinite(value) && value >= 0) return Status::Ok();
  return Status::InvalidArgument(field + " must be finite and not negative, got " + Format(value));
}

Status Share(const std::string& field, double value) {
  if (std::isfinite(value) && value >= 0 && value <= 1) return Status::Ok();
  return Status::InvalidArgument(field + " must be within [0, 1], got " + Format(value));
}

// Physics and criteria are optional (0 = not described), but what is given must make sense.
Status ValidatePhysicsAndCriteria(const PlatformDescription& platform) {
  const RobotPhysics& p = platform.physics;
  COMOT_RETURN_IF_ERROR(NotNegative("physics.body_length", p.body_length));
  COMOT_RETURN_IF_ERROR(NotNegative("physics.speed_unit_per_second", p.speed_unit_per_second));
  COMOT_RETURN_IF_ERROR(NotNegative("physics.max_deceleration", p.max_deceleration));
  const CollectiveCriteria& c = platform.collective;
  COMOT_RETURN_IF_ERROR(NotNegative("collective.link_length", c.link_length));
  if (!c.described()) return Status::Ok();
  if (p.body_length <= 0) {
    return Status::InvalidArgument("collective criteria need physics.body_length (their spacing is in bodies)");
  }
  COMOT_RETURN_IF_ERROR(Share("collective.min_group_share", c.min_group_share));
  COMOT_RETURN_IF_ERROR(Share("collective.min_polarisation", c.min_polarisation));
  COMOT_RETURN_IF_ERROR(NotNegative("collective.min_spacing_bodies", c.min_spacing_bodies));
  COMOT_RETURN_IF_ERROR(NotNegative("collective.min_speed", c.min_speed));
  COMOT_RETURN_IF_ERROR(NotNegative("collective.contact_distance", c.contact_distance));
  COMOT_RETURN_IF_ERROR(NotNegative("collective.transient_seconds", c.transient_seconds));
  return Share("collective.min_window_share", c.min_window_share);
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
  return ValidatePhysicsAndCriteria(platform);
}

nlohmann::ordered_json PlatformToJson(const PlatformDescription& platform) {
  nlohmann::ordered_json bounds = nlohmann::ordered_json::object();
  for (int i = 0; i < kParamCount; ++i) {
    bounds[std::string(kParamNames[i])] = {{"min", platform.bounds[i].min}, {"max", platform.bounds[i].max}};
  }
  nlohmann::ordered_json out = {{"name", platform.name},
                                {"agent_count", platform.agent_count},
                                {"arena", {{"width", platform.arena_width}, {"height", platform.arena_height}}},
                                {"tick_seconds", platform.tick_seconds},
                                {"units", {{"length", platform.length_unit}, {"speed", platform.speed_unit}}},
                                {"bounds", std::move(bounds)}};
  if (platform.physics.described()) out["physics"] = NumbersToJson(kRobotPhysicsFields, platform.physics);
  if (platform.collective.described()) out["collective"] = NumbersToJson(kCollectiveCriteriaFields, platform.collective);
  return out;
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
