#include "server/core/library_manager.h"

#include "server/core/library_versions.h"
#include "server/core/stored_robot_data.h"

namespace comot {

Result<LibraryVersionInfo> LibraryManager::RebuildLibrary(std::string_view platform, const LibraryOptions& options,
                                                          bool activate) {
  Result<PlatformDescription> description = platforms_.Description(platform);
  if (!description.ok()) return description.status();
  COMOT_RETURN_IF_ERROR(ValidateLibraryOptions(options, artefacts_));
  Result<StoredRobotData> stored = LoadStoredRobotData(store_, platform, BehaviourSelection::kLabelled);
  if (!stored.ok()) return stored.status();
  if (stored->data.behaviours.empty()) {
    return Status::FailedPrecondition("platform " + std::string(platform) +
                                      " has no robot data to build a library from: no behaviour labelled random or "
                                      "collective has telemetry windows");
  }
  Result<TransferLibrary> library = BuildLibrary(artefacts_.source_statistics, stored->data, *description, options);
  if (!library.ok()) return WithContext("building the library: ", library.status());
  return AddVersion(VersionRecordOf(*library, "rebuild", std::nullopt,
                                    "rebuilt from " + std::to_string(stored->data.behaviours.size()) + " behaviours, " +
                                        std::to_string(stored->windows) + " windows",
                                    stored->windows),
                    activate);
}

Result<std::vector<LibraryVersionInfo>> LibraryManager::ListLibraryVersions(std::string_view platform) {
  Result<std::vector<LibraryVersionRecord>> records = store_.ListLibraryVersions(platform);
  if (!records.ok()) return records.status();
  Result<std::optional<int>> active = store_.ActiveVersion(platform);
  if (!active.ok()) return active.status();
  std::vector<LibraryVersionInfo> versions;
  for (LibraryVersionRecord& record : *records) {
    const bool is_active = *active == record.version;
    versions.push_back({std::move(record), is_active});
  }
  return versions;
}

Result<LibraryVersionDetail> LibraryManager::GetLibraryVersion(std::string_view platform, std::optional<int> version) {
  Result<int> number = VersionOrActive(platform, version);
  if (!number.ok()) return number.status();
  Result<LibraryVersionRecord> record = store_.GetLibraryVersion(platform, *number);
  if (!record.ok()) return record.status();
  Result<std::shared_ptr<const TransferLibrary>> library = cache_.Get(platform, *number);
  if (!library.ok()) return library.status();
  Result<std::optional<int>> active = store_.ActiveVersion(platform);
  if (!active.ok()) return active.status();
  return LibraryVersionDetail{{std::move(*record), *active == *number}, std::move(*library)};
}

Result<ActivationChange> LibraryManager::SetActiveVersion(std::string_view platform, int version) {
  Result<std::optional<int>> previous = store_.ActiveVersion(platform);
  if (!previous.ok()) return previous.status();
  COMOT_RETURN_IF_ERROR(store_.SetActiveVersion(platform, version));
  Result<LibraryVersionRecord> record = store_.GetLibraryVersion(platform, version);
  if (!record.ok()) return record.status();
  observer_.OnActiveLibrary(platform, version, record->random_count, record->collective_count);
  return ActivationChange{{std::move(*record), true}, *previous};
}

Result<ExportedLibrary> LibraryManager::ExportLibrary(std::string_view platform, std::optional<int> version) {
  Result<int> number = VersionOrActive(platform, version);
  if (!number.ok()) return number.status();
  Result<LibraryVersionRecord> record = store_.GetLibraryVersion(platform, *number);
  if (!record.ok()) return record.status();
  return ExportedLibrary{record->platform, record->version, std::move(record->library_json)};
}

Result<LibraryVersionInfo> LibraryManager::ImportLibrary(std::string_view platform, std::string_view library_json,
                                                         bool activate) {
  if (Result<PlatformDescription> description = platforms_.Description(platform); !description.ok()) {
    return description.status();
  }
  Result<TransferLibrary> library = TransferLibrary::FromJson(library_json);
  if (!library.ok()) return WithContext("library_json: ", library.status());
  if (library->platform != platform) {
    return Status::InvalidArgument("library_json is a library of platform '" + library->platform + "', not '" +
                                   std::string(platform) + "'");
  }
  COMOT_RETURN_IF_ERROR(WithContext("library_json: ", CheckLibraryFitsServer(*library, artefacts_)));
  return AddVersion(VersionRecordOf(*library, "import", std::nullopt, "imported", 0), activate);
}

Result<std::vector<GrowthRecord>> LibraryManager::GrowthHistory(std::string_view platform) {
  return store_.ListGrowth(platform);
}

Result<LibraryVersionInfo> LibraryManager::AddVersion(LibraryVersionRecord record, bool activate) {
  // A platform's first version is active whatever the caller asked: with no active version, Tune
  // has nothing to use, and no earlier choice can be overridden.
  Result<std::optional<int>> active = store_.ActiveVersion(record.platform);
  if (!active.ok()) return active.status();
  activate = activate || !active->has_value();
  Result<int> version = activate ? store_.AddLibraryVersionAndActivate(record) : store_.AddLibraryVersion(record);
  if (!version.ok()) return version.status();
  Result<LibraryVersionRecord> stored = store_.GetLibraryVersion(record.platform, *version);
  if (!stored.ok()) return stored.status();
  if (activate) observer_.OnActiveLibrary(record.platform, *version, record.random_count, record.collective_count);
  return LibraryVersionInfo{std::move(*stored), activate};
}

Result<int> LibraryManager::VersionOrActive(std::string_view platform, std::optional<int> version) {
  if (version) return *version;
  Result<std::optional<int>> active = store_.ActiveVersion(platform);
  if (!active.ok()) return active.status();
  if (!active->has_value())
    return Status::NotFound("platform " + std::string(platform) + " has no active library version");
  return **active;
}

}  // namespace comot
