// LibraryService's calls as transport-free handlers over the service core: platforms, behaviours,
// library versions, rebuild, growth, rollback, export/import and growth history. The gRPC service
// (library_service.h) and the HTTP routes (http_routes.h) both call these.
#pragma once

#include <grpcpp/support/status.h>

#include "comot/v1/library.pb.h"
#include "server/core/service_core.h"

namespace comot::server {

class LibraryApi {
 public:
  explicit LibraryApi(ServiceCore& core) : core_(core) {}

  grpc::Status CreatePlatform(const v1::CreatePlatformRequest& request, v1::Platform* response);
  grpc::Status ListPlatforms(const v1::ListPlatformsRequest& request, v1::ListPlatformsResponse* response);
  grpc::Status GetPlatform(const v1::GetPlatformRequest& request, v1::Platform* response);
  grpc::Status ListBehaviours(const v1::ListBehavioursRequest& request, v1::ListBehavioursResponse* response);
  grpc::Status ListLibraryVersions(const v1::ListLibraryVersionsRequest& request,
                                   v1::ListLibraryVersionsResponse* response);
  grpc::Status GetLibraryVersion(const v1::GetLibraryVersionRequest& request, v1::LibraryVersion* response);
  grpc::Status RebuildLibrary(const v1::RebuildLibraryRequest& request, v1::LibraryVersion* response);
  grpc::Status GrowLibrary(const v1::GrowLibraryRequest& request, v1::Job* response);
  grpc::Status SetActiveVersion(const v1::SetActiveVersionRequest& request, v1::SetActiveVersionResponse* response);
  grpc::Status ExportLibrary(const v1::ExportLibraryRequest& request, v1::ExportLibraryResponse* response);
  grpc::Status ImportLibrary(const v1::ImportLibraryRequest& request, v1::LibraryVersion* response);
  grpc::Status GetGrowthHistory(const v1::GetGrowthHistoryRequest& request, v1::GetGrowthHistoryResponse* response);

 private:
  ServiceCore& core_;
};

}  // namespace comot::server
