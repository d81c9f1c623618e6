#include "server/core/library_versions.h"

#include "engine/transfer/robot_recognition.h"

namespace comot {

LibraryVersionRecord VersionRecordOf(const TransferLibrary& library, std::string origin,
                                     std::optional<std::string> job_id, std::string note, std::int64_t window_count) {
  LibraryVersionRecord record;
  record.platform = library.platform;
  record.library_json = library.ToJson();
  record.mode = std::string(ModeName(library.options.transfer.mode));
  record.view = std::string(ViewName(library.options.view));
  record.selection = std::string(SelectionName(library.options.transfer.selection));
  record.source_statistics_id = library.source_statistics_id;
  record.balance = std::string(BalanceName(library.options.balance));
  record.configuration = std::string(ConfigurationTransferName(library.options.configuration));
  record.source_structured_share = library.source_structured_share;
  record.random_count = library.random_behaviours;
  record.collective_count = library.collective_behaviours;
  record.window_count = window_count;
  record.build_seconds = library.metrics.build_seconds;
  record.robot_rows = static_cast<std::int64_t>(library.metrics.robot_rows);
  record.mean_parameter_kld = library.metrics.mean_config_kld;
  record.mean_feature_kld = library.metrics.mean_feature_kld;
  record.origin = std::move(origin);
  record.job_id = std::move(job_id);
  record.note = std::move(note);
  return record;
}

Status ValidateLibraryOptions(const LibraryOptions& options, const ServerArtefacts& artefacts) {
  // The compatibility rule reads only the options, so a library carrying them answers for any build.
  TransferLibrary probe;
  probe.options = options;
  if (Status s = CheckCompatible(artefacts.knowledge_base, &probe); !s.ok()) {
    return Status::InvalidArgument("options.view: " + s.message());
  }
  return Status::Ok();
}

Status CheckLibraryFitsServer(const TransferLibrary& library, const ServerArtefacts& artefacts) {
  if (library.source_statistics_id != artefacts.source_statistics_id) {
    return Status::FailedPrecondition("the library was built against boid source statistics " +
                                      library.source_statistics_id + ", this server has " +
                                      artefacts.source_statistics_id);
  }
  return CheckCompatible(artefacts.knowledge_base, &library);
}

}  // namespace comot
