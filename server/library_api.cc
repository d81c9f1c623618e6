#include "server/library_api.h"

#include <algorithm>

#include "server/jobs_conversion.h"
#include "server/library_conversion.h"
#include "server/pagination.h"
#include "server/types_conversion.h"
#include "server/unary_call.h"

namespace comot::server {

grpc::Status LibraryApi::CreatePlatform(const v1::CreatePlatformRequest& request, v1::Platform* response) {
  Result<PlatformDescription> description = NewPlatformFromProto(request);
  if (!description.ok()) return ToGrpcStatus(description.status());
  return Answer(core_.platforms().CreatePlatform(*description), response,
                [](const PlatformInfo& platform, v1::Platform* out) { ToProto(platform, out); });
}

grpc::Status LibraryApi::ListPlatforms(const v1::ListPlatformsRequest&, v1::ListPlatformsResponse* response) {
  return Answer(core_.platforms().ListPlatforms(), response,
                [](const std::vector<PlatformInfo>& platforms, v1::ListPlatformsResponse* out) {
                  for (const PlatformInfo& platform : platforms) ToProto(platform, out->add_platforms());
                });
}

grpc::Status LibraryApi::GetPlatform(const v1::GetPlatformRequest& request, v1::Platform* response) {
  return Answer(core_.platforms().GetPlatform(request.platform()), response,
                [](const PlatformInfo& platform, v1::Platform* out) { ToProto(platform, out); });
}

grpc::Status LibraryApi::ListBehaviours(const v1::ListBehavioursRequest& request,
                                        v1::ListBehavioursResponse* response) {
  std::optional<std::string> label;
  if (request.has_label()) {
    Result<std::string> name = LabelFromProto(request.label(), "label");
    if (!name.ok()) return ToGrpcStatus(name.status());
    label = *name;
  }
  Result<std::vector<BehaviourRecord>> behaviours = core_.platforms().ListBehaviours(request.platform());
  if (behaviours.ok() && label) {
    std::erase_if(*behaviours, [&](const BehaviourRecord& b) { return b.label != *label; });
  }
  return Answer(behaviours, response, [&](const std::vector<BehaviourRecord>& all, v1::ListBehavioursResponse* out) {
    Result<std::span<const BehaviourRecord>> page =
        Page(all, request.page_size(), request.page_token(),
             [](const BehaviourRecord& b) { return std::to_string(b.id); }, out->mutable_next_page_token());
    if (!page.ok()) return page.status();
    for (const BehaviourRecord& behaviour : *page) ToProto(behaviour, out->add_behaviours());
    return Status::Ok();
  });
}

grpc::Status LibraryApi::ListLibraryVersions(const v1::ListLibraryVersionsRequest& request,
                                             v1::ListLibraryVersionsResponse* response) {
  Result<std::vector<LibraryVersionInfo>> versions = core_.libraries().ListLibraryVersions(request.platform());
  if (versions.ok()) std::reverse(versions->begin(), versions->end());  // newest first
  return Answer(versions, response,
                [&](const std::vector<LibraryVersionInfo>& all, v1::ListLibraryVersionsResponse* out) {
                  Result<std::span<const LibraryVersionInfo>> page = Page(
                      all, request.page_size(), request.page_token(),
                      [](const LibraryVersionInfo& v) { return std::to_string(v.record.version); },
                      out->mutable_next_page_token());
                  if (!page.ok()) return page.status();
                  for (const LibraryVersionInfo& version : *page) ToProto(version, out->add_versions());
                  return Status::Ok();
                });
}

grpc::Status LibraryApi::GetLibraryVersion(const v1::GetLibraryVersionRequest& request,
                                           v1::LibraryVersion* response) {
  Result<std::optional<int>> version =
      OptionalVersionFromProto(request.has_version(), request.version(), request.platform());
  if (!version.ok()) return ToGrpcStatus(version.status());
  return Answer(core_.libraries().GetLibraryVersion(request.platform(), *version), response,
                [&](const LibraryVersionDetail& detail, v1::LibraryVersion* out) {
                  ToProto(detail, request.include_library_json(), out);
                });
}

grpc::Status LibraryApi::RebuildLibrary(const v1::RebuildLibraryRequest& request, v1::LibraryVersion* response) {
  Result<LibraryOptions> options =
      LibraryOptionsFromProto(request.mode(), request.view(), request.selection(), request.balance(),
                              request.configuration());
  if (!options.ok()) return ToGrpcStatus(options.status());
  return Answer(core_.libraries().RebuildLibrary(request.platform(), *options, request.activate()), response,
                [](const LibraryVersionInfo& version, v1::LibraryVersion* out) { ToProto(version, out); });
}

grpc::Status LibraryApi::GrowLibrary(const v1::GrowLibraryRequest& request, v1::Job* response) {
  Result<GrowthRequest> growth = GrowthRequestFromProto(request);
  if (!growth.ok()) return ToGrpcStatus(growth.status());
  return Answer(core_.jobs().StartGrowth(request.platform(), *growth), response,
                [](const JobRecord& job, v1::Job* out) { return ToProto(job, out); });
}

grpc::Status LibraryApi::SetActiveVersion(const v1::SetActiveVersionRequest& request,
                                          v1::SetActiveVersionResponse* response) {
  Result<int> version = VersionFromProto(request.version(), request.platform());
  if (!version.ok()) return ToGrpcStatus(version.status());
  return Answer(core_.libraries().SetActiveVersion(request.platform(), *version), response,
                [](const ActivationChange& change, v1::SetActiveVersionResponse* out) { ToProto(change, out); });
}

grpc::Status LibraryApi::ExportLibrary(const v1::ExportLibraryRequest& request, v1::ExportLibraryResponse* response) {
  Result<std::optional<int>> version =
      OptionalVersionFromProto(request.has_version(), request.version(), request.platform());
  if (!version.ok()) return ToGrpcStatus(version.status());
  return Answer(core_.libraries().ExportLibrary(request.platform(), *version), response,
                [](const ExportedLibrary& exported, v1::ExportLibraryResponse* out) { ToProto(exported, out); });
}

grpc::Status LibraryApi::ImportLibrary(const v1::ImportLibraryRequest& request, v1::LibraryVersion* response) {
  return Answer(core_.libraries().ImportLibrary(request.platform(), request.library_json(), request.activate()),
                response, [](const LibraryVersionInfo& version, v1::LibraryVersion* out) { ToProto(version, out); });
}

grpc::Status LibraryApi::GetGrowthHistory(const v1::GetGrowthHistoryRequest& request,
                                          v1::GetGrowthHistoryResponse* response) {
  return Answer(core_.libraries().GrowthHistory(request.platform()), response,
                [](const std::vector<GrowthRecord>& steps, v1::GetGrowthHistoryResponse* out) {
                  for (const GrowthRecord& step : steps) COMOT_RETURN_IF_ERROR(ToProto(step, out->add_steps()));
                  return Status::Ok();
                });
}

}  // namespace comot::server
