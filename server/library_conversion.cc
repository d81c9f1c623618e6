#include "server/library_conversion.h"

#include <array>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/recognition/knowledge_base.h"
#include "server/types_conversion.h"
#include "storage/validation.h"

namespace comot::server {
namespace {

// The length units a new platform may be measured in (types.proto, PlatformDescription.length_unit).
// Positions, radii, the arena and the robot's physics are all in it, so a name no reader can interpret
// ("meter", "M") leaves every length of the platform ambiguous to the people and clients reading it.
// Only new platforms are judged: the bundled ones (data/platforms.json) and those stored already keep
// theirs. Speed units stay free text — a robot's own scale, such as "sphero speed unit (0-255)", is
// what physics.speed_unit_per_second translates.
constexpr std::array<std::string_view, 4> kLengthUnits = {"m", "cm", "mm", "boid"};

// The views the contract offers (library.proto, LibraryVersion.view). The knowledge base comotd
// ships reads "recognition" (data/knowledge_base.json), and a raw12 library maps the raw features the
// knowledge base projects itself (engine/transfer/robot_recognition.h). A "recognition7" library would
// need a knowledge base on DESIGN's seven features, which comotd does not ship, so the contract does
// not offer it (issue 16).
std::optional<FeatureView> OfferedViewFromName(std::string_view name) {
  const std::optional<FeatureView> view = ViewFromName(name);
  return view == FeatureView::kRecognition7 ? std::nullopt : view;
}

template <typename T>
Status ChooseByName(std::string_view field, std::string_view name, std::optional<T> (*from_name)(std::string_view),
                    std::string_view choices, T* out) {
  if (name.empty()) return Status::Ok();
  const std::optional<T> value = from_name(name);
  if (!value) {
    return Status::InvalidArgument(std::string(field) + ": '" + std::string(name) + "' is not one of " +
                                   std::string(choices));
  }
  *out = *value;
  return Status::Ok();
}

void ToProto(const FeatureStatistics& stats, v1::FeatureStatistics* out) {
  out->set_mean(stats.mean);
  out->set_sd(stats.sd);
  out->set_min(stats.min);
  out->set_max(stats.max);
  out->set_mean_abs(stats.mean_abs);
}

void AddMappings(const TransferMapping& mapping, google::protobuf::RepeatedPtrField<v1::FeatureMapping>* out) {
  for (const FeatureMapping& m : mapping.features) {
    v1::FeatureMapping* to = out->Add();
    to->set_target_feature(mapping.target_names.at(static_cast<size_t>(m.target)));
    to->set_source_feature(mapping.source_names.at(static_cast<size_t>(m.source)));
    to->set_kld(m.kld);
    ToProto(m.source_stats, to->mutable_source());
    ToProto(m.target_stats, to->mutable_target());
    to->set_degenerate(m.degenerate);
  }
}

void ToProto(const TransferMapping& parameters, const TransferMapping& features, v1::TransferMapping* out) {
  AddMappings(parameters, out->mutable_parameters());
  AddMappings(features, out->mutable_features());
}

}  // namespace

void ToProto(const PlatformInfo& platform, v1::Platform* out) {
  ToProto(platform.description, out->mutable_description());
  if (platform.active_version) out->set_active_library_version(*platform.active_version);
  ToProto(platform.behaviours, out->mutable_behaviours());
  SetTimestamp(platform.created_at_ms, out->mutable_created_at());
  out->set_window_count(static_cast<std::uint64_t>(platform.window_count));
}

Result<PlatformDescription> NewPlatformFromProto(const v1::CreatePlatformRequest& request) {
  if (!request.has_description()) return Status::InvalidArgument("description is missing");
  Result<PlatformDescription> description = DescriptionFromProto(request.description(), "description");
  if (!description.ok()) return description.status();
  COMOT_RETURN_IF_ERROR(ValidateOneOf("description.length_unit", description->length_unit, kLengthUnits));
  return description;
}

Result<LibraryOptions> LibraryOptionsFromProto(std::string_view mode, std::string_view view,
                                               std::string_view selection, std::string_view balance,
                                               std::string_view configuration) {
  LibraryOptions options;
  COMOT_RETURN_IF_ERROR(ChooseByName("mode", mode, &ModeFromName, "paper, robust", &options.transfer.mode));
  COMOT_RETURN_IF_ERROR(
      ChooseByName("view", view, &OfferedViewFromName, "recognition, raw12", &options.view));
  COMOT_RETURN_IF_ERROR(ChooseByName("selection", selection, &SelectionFromName, "same_name, min_kld, max_kld",
                                     &options.transfer.selection));
  COMOT_RETURN_IF_ERROR(
      ChooseByName("balance", balance, &BalanceFromName, "class_balanced, robot_share", &options.balance));
  COMOT_RETURN_IF_ERROR(ChooseByName("configuration", configuration, &ConfigurationTransferFromName,
                                     "grounded, algorithm1, bounds", &options.configuration));
  return options;
}

void ToProto(const LibraryVersionInfo& version, v1::LibraryVersion* out) {
  const LibraryVersionRecord& r = version.record;
  out->set_platform(r.platform);
  out->set_version(r.version);
  out->set_active(version.active);
  SetTimestamp(r.created_at_ms, out->mutable_created_at());
  out->set_origin(r.origin);
  out->set_job_id(r.job_id.value_or(""));
  out->set_mode(r.mode);
  out->set_view(r.view);
  out->set_selection(r.selection);
  out->set_source_statistics_id(r.source_statistics_id);
  out->set_balance(r.balance);
  out->set_configuration(r.configuration);
  out->set_source_structured_share(r.source_structured_share);
  out->mutable_counts()->set_random(static_cast<std::uint64_t>(r.random_count));
  out->mutable_counts()->set_collective(static_cast<std::uint64_t>(r.collective_count));
  out->set_window_count(static_cast<std::uint64_t>(r.window_count));
  v1::LibraryBuildMetrics* metrics = out->mutable_metrics();
  metrics->set_build_seconds(r.build_seconds);
  metrics->set_robot_rows(static_cast<std::uint64_t>(r.robot_rows));
  metrics->set_mean_parameter_kld(r.mean_parameter_kld);
  metrics->set_mean_feature_kld(r.mean_feature_kld);
}

void ToProto(const LibraryVersionDetail& version, bool include_library_json, v1::LibraryVersion* out) {
  ToProto(version.info, out);
  const TransferLibrary& library = *version.library;
  ToProto(library.config_r2b, library.features_r2b, out->mutable_robot_to_boid());
  ToProto(library.config_b2r, library.features_b2r, out->mutable_boid_to_robot());
  if (include_library_json) out->set_library_json(version.info.record.library_json);
}

void ToProto(const ActivationChange& change, v1::SetActiveVersionResponse* out) {
  ToProto(change.active, out->mutable_active());
  if (change.previous_version) out->set_previous_version(*change.previous_version);
}

void ToProto(const ExportedLibrary& exported, v1::ExportLibraryResponse* out) {
  out->set_platform(exported.platform);
  out->set_version(exported.version);
  out->set_library_json(exported.library_json);
}

Status ToProto(const GrowthRecord& record, v1::GrowthStep* out) {
  const nlohmann::json metrics = nlohmann::json::parse(record.metrics_json, nullptr, /*allow_exceptions=*/false);
  const auto bad = [&] {
    return Status::Internal("growth step " + std::to_string(record.id) + " of platform " + record.platform +
                            " has an unreadable metrics record");
  };
  if (!metrics.is_object() || !metrics.contains("tuned_params") || !metrics["tuned_params"].is_object()) return bad();
  out->set_index(record.id);
  out->set_iteration(static_cast<std::uint32_t>(record.iteration));
  SetTimestamp(record.created_at_ms, out->mutable_created_at());
  out->set_library_version(record.library_version);
  out->mutable_counts()->set_random(static_cast<std::uint64_t>(record.random_count));
  out->mutable_counts()->set_collective(static_cast<std::uint64_t>(record.collective_count));
  out->set_start_behaviour_id(metrics.value("tuned_from_behaviour_id", std::int64_t{0}));
  out->set_tuned_behaviour_id(metrics.value("tuned_behaviour_id", std::int64_t{0}));
  SwarmParams tuned;
  for (int p = 0; p < kParamCount; ++p) {
    const nlohmann::json& value = metrics["tuned_params"].value(std::string(kParamNames[p]), nlohmann::json());
    if (!value.is_number()) return bad();
    tuned.values[p] = value.get<double>();
  }
  ToProto(tuned, out->mutable_tuned_params());
  out->set_robot_reward(Reward(record.library_structured_fraction));
  out->set_library_structured_fraction(record.library_structured_fraction);
  out->set_label(record.label == "collective" ? v1::LABEL_COLLECTIVE : v1::LABEL_RANDOM);
  if (record.ground_truth_share) out->set_ground_truth_share(*record.ground_truth_share);
  out->set_explored(record.explored);
  return Status::Ok();
}

}  // namespace comot::server
