#include "server/core/platform_catalog.h"

#include <nlohmann/json.hpp>

#include "engine/platform/platform_json.h"
#include "server/core/telemetry_window.h"

namespace comot {
namespace {

// A presets document holding only `platform`'s section, so a platform's stored presets parse with
// ParsePresets like the bundled file.
std::string PresetsDocumentOf(const nlohmann::json& all_presets, const std::string& platform) {
  nlohmann::json section = {{"presets", nlohmann::json::object()}};
  if (all_presets.contains("platforms") && all_presets["platforms"].contains(platform)) {
    section = all_presets["platforms"][platform];
  }
  return nlohmann::json{{"platforms", {{platform, section}}}}.dump();
}

}  // namespace

Result<int> PlatformCatalog::SeedBundledPlatforms() {
  const nlohmann::json all_presets = nlohmann::json::parse(artefacts_.TextOf(kPresetsFile));
  std::vector<SeedPlatform> seeds;
  for (const PlatformDescription& d : artefacts_.platforms) {
    seeds.push_back(
        {d.name, PlatformToJsonText(d), PresetsDocumentOf(all_presets, d.name), artefacts_.PresetsOf(d.name)});
  }
  return store_.SeedPlatforms(seeds);
}

Result<PlatformInfo> PlatformCatalog::CreatePlatform(const PlatformDescription& description) {
  COMOT_RETURN_IF_ERROR(WithContext("description: ", ValidatePlatformDescription(description)));
  if (description.tick_seconds <= 0.0) {
    return Status::InvalidArgument("description: tick_seconds must be positive for a robot platform");
  }
  if (description.agent_count > kMaxWindowRobots) {
    return Status::InvalidArgument("description: agent_count " + std::to_string(description.agent_count) +
                                   " exceeds the " + std::to_string(kMaxWindowRobots) +
                                   " robots a telemetry window may hold");
  }
  Result<PlatformRecord> created =
      store_.CreatePlatform({description.name, PlatformToJsonText(description),
                             PresetsDocumentOf(nlohmann::json::object(), description.name), 0});
  if (!created.ok()) return created.status();
  return InfoOf(*created);
}

Result<std::vector<PlatformInfo>> PlatformCatalog::ListPlatforms() {
  Result<std::vector<PlatformRecord>> records = store_.ListPlatforms();
  if (!records.ok()) return records.status();
  std::vector<PlatformInfo> platforms;
  for (const PlatformRecord& record : *records) {
    Result<PlatformInfo> info = InfoOf(record);
    if (!info.ok()) return info.status();
    platforms.push_back(std::move(*info));
  }
  return platforms;
}

Result<PlatformInfo> PlatformCatalog::GetPlatform(std::string_view name) {
  Result<PlatformRecord> record = store_.GetPlatform(name);
  if (!record.ok()) return record.status();
  return InfoOf(*record);
}

Result<std::vector<BehaviourRecord>> PlatformCatalog::ListBehaviours(std::string_view platform) {
  return store_.ListBehaviours(platform);
}

Result<PlatformDescription> PlatformCatalog::Description(std::string_view name) {
  {
    std::lock_guard lock(mutex_);
    if (auto it = descriptions_.find(name); it != descriptions_.end()) return it->second;
  }
  Result<PlatformRecord> record = store_.GetPlatform(name);
  if (!record.ok()) return record.status();
  Result<PlatformDescription> description = PlatformFromJsonText(record->description_json);
  if (!description.ok()) {
    return Status::Internal("stored description of platform '" + record->name + "': " + description.status().message());
  }
  std::lock_guard lock(mutex_);
  descriptions_.emplace(record->name, *description);
  return description;
}

Result<PlatformInfo> PlatformCatalog::InfoOf(const PlatformRecord& record) {
  PlatformInfo info;
  Result<PlatformDescription> description = Description(record.name);
  if (!description.ok()) return description.status();
  info.description = std::move(*description);
  info.created_at_ms = record.created_at_ms;
  Result<std::optional<int>> active = store_.ActiveVersion(record.name);
  if (!active.ok()) return active.status();
  info.active_version = *active;
  info.behaviours = record.behaviours;
  info.window_count = record.window_count;
  return info;
}

}  // namespace comot
