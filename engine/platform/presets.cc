#include "engine/platform/presets.h"

#include <charconv>
#include <cmath>
#include <cstdio>

#include <nlohmann/json.hpp>

namespace comot {
namespace {

// Applies {"Wa": 0.5, ...} onto params; `where` prefixes error messages.
Status ApplyValues(const nlohmann::json& values, const std::string& where, SwarmParams& params,
                   std::array<bool, kParamCount>& seen) {
  if (!values.is_object()) return Status::InvalidArgument(where + ": expected an object of parameters");
  for (const auto& [key, value] : values.items()) {
    const auto param = ParamFromName(key);
    if (!param) return Status::InvalidArgument(where + ": unknown parameter '" + key + "'");
    if (!value.is_number() || !std::isfinite(value.get<double>())) {
      return Status::InvalidArgument(where + ": " + key + " must be a finite number");
    }
    params[*param] = value.get<double>();
    seen[static_cast<int>(*param)] = true;
  }
  return Status::Ok();
}

}  // namespace

Result<std::vector<Preset>> ParsePresets(std::string_view json_text) {
  const nlohmann::json doc = nlohmann::json::parse(json_text, nullptr, false);
  if (doc.is_discarded() || !doc.is_object() || !doc.contains("platforms") ||
      !doc["platforms"].is_object()) {
    return Status::InvalidArgument("presets: expected a JSON object with a 'platforms' object");
  }
  std::vector<Preset> presets;
  for (const auto& [platform, body] : doc["platforms"].items()) {
    SwarmParams defaults;
    std::array<bool, kParamCount> default_seen{};
    if (body.contains("defaults")) {
      Status s = ApplyValues(body["defaults"], "presets." + platform + ".defaults", defaults, default_seen);
      if (!s.ok()) return s;
    }
    if (!body.contains("presets") || !body["presets"].is_object()) {
      return Status::InvalidArgument("presets." + platform + ": missing 'presets' object");
    }
    for (const auto& [name, entry] : body["presets"].items()) {
      const std::string where = "presets." + platform + "." + name;
      Preset preset{platform, name, entry.value("description", ""), entry.value("intent", ""), defaults};
      std::array<bool, kParamCount> seen = default_seen;
      Status s = ApplyValues(entry.value("params", nlohmann::json::object()), where, preset.params, seen);
      if (!s.ok()) return s;
      for (int i = 0; i < kParamCount; ++i) {
        if (!seen[i]) {
          return Status::InvalidArgument(where + ": " + std::string(kParamNames[i]) +
                                         " is neither given nor a platform default");
        }
      }
      presets.push_back(std::move(preset));
    }
  }
  return presets;
}

const Preset* FindPreset(const std::vector<Preset>& presets, std::string_view platform,
                         std::string_view name) {
  for (const Preset& p : presets) {
    if (p.platform == platform && p.name == name) return &p;
  }
  return nullptr;
}

std::vector<Preset> PresetsOf(const std::vector<Preset>& presets, std::string_view platform,
                              std::string_view intent) {
  std::vector<Preset> out;
  for (const Preset& p : presets) {
    if (p.platform == platform && (intent.empty() || p.intent == intent)) out.push_back(p);
  }
  return out;
}

Result<SwarmParams> ParseParamAssignments(std::string_view text, SwarmParams base) {
  while (!text.empty()) {
    const size_t comma = text.find(',');
    const std::string_view item = text.substr(0, comma);
    const size_t equals = item.find('=');
    if (equals == std::string_view::npos) {
      return Status::InvalidArgument("'" + std::string(item) + "' is not of the form Name=value");
    }
    const std::string_view key = item.substr(0, equals);
    const std::string_view number = item.substr(equals + 1);
    const auto param = ParamFromName(key);
    if (!param) {
      return Status::InvalidArgument("unknown parameter '" + std::string(key) +
                                     "' (expected Ws, Wa, Wc, Vmax, Vmin, Rs, Rc, Ra, Ps, Pc, Pa)");
    }
    double value = 0.0;
    const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), value);
    if (error != std::errc() || end != number.data() + number.size() || !std::isfinite(value)) {
      return Status::InvalidArgument(std::string(key) + ": '" + std::string(number) +
                                     "' is not a finite number");
    }
    base[*param] = value;
    if (comma == std::string_view::npos) break;
    text.remove_prefix(comma + 1);
  }
  return base;
}

std::string FormatParamAssignments(const SwarmParams& params) {
  std::string out;
  for (int i = 0; i < kParamCount; ++i) {
    char buffer[48];
    std::snprintf(buffer, sizeof buffer, "%s%s=%.4g", i ? "," : "", std::string(kParamNames[i]).c_str(),
                  params.values[i]);
    out += buffer;
  }
  return out;
}

}  // namespace comot
