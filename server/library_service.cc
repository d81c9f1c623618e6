#include "server/library_service.h"

#include "server/unary_call.h"

namespace comot::server {

grpc::Status LibraryService::CreatePlatform(grpc::ServerContext* context, const v1::CreatePlatformRequest* request,
                                            v1::Platform* response) {
  return ServeUnary(auth_, api::kCreatePlatform, *context, api_, &LibraryApi::CreatePlatform, *request, response);
}

grpc::Status LibraryService::ListPlatforms(grpc::ServerContext* context, const v1::ListPlatformsRequest* request,
                                           v1::ListPlatformsResponse* response) {
  return ServeUnary(auth_, api::kListPlatforms, *context, api_, &LibraryApi::ListPlatforms, *request, response);
}

grpc::Status LibraryService::GetPlatform(grpc::ServerContext* context, const v1::GetPlatformRequest* request,
                                         v1::Platform* response) {
  return ServeUnary(auth_, api::kGetPlatform, *context, api_, &LibraryApi::GetPlatform, *request, response);
}

grpc::Status LibraryService::ListBehaviours(grpc::ServerContext* context, const v1::ListBehavioursRequest* request,
                                            v1::ListBehavioursResponse* response) {
  return ServeUnary(auth_, api::kListBehaviours, *context, api_, &LibraryApi::ListBehaviours, *request, response);
}

grpc::Status LibraryService::ListLibraryVersions(grpc::ServerContext* context, const v1::ListLibraryVersionsRequest* request,
                                                 v1::ListLibraryVersionsResponse* response) {
  return ServeUnary(auth_, api::kListLibraryVersions, *context, api_, &LibraryApi::ListLibraryVersions, *request, response);
}

grpc::Status LibraryService::GetLibraryVersion(grpc::ServerContext* context, const v1::GetLibraryVersionRequest* request,
                                               v1::LibraryVersion* response) {
  return ServeUnary(auth_, api::kGetLibraryVersion, *context, api_, &LibraryApi::GetLibraryVersion, *request, response);
}

grpc::Status LibraryService::RebuildLibrary(grpc::ServerContext* context, const v1::RebuildLibraryRequest* request,
                                            v1::LibraryVersion* response) {
  return ServeUnary(auth_, api::kRebuildLibrary, *context, api_, &LibraryApi::RebuildLibrary, *request, response);
}

grpc::Status LibraryService::GrowLibrary(grpc::ServerContext* context, const v1::GrowLibraryRequest* request,
                                         v1::Job* response) {
  return ServeUnary(auth_, api::kGrowLibrary, *context, api_, &LibraryApi::GrowLibrary, *request, response);
}

grpc::Status LibraryService::SetActiveVersion(grpc::ServerContext* context, const v1::SetActiveVersionRequest* request,
                                              v1::SetActiveVersionResponse* response) {
  return ServeUnary(auth_, api::kSetActiveVersion, *context, api_, &LibraryApi::SetActiveVersion, *request, response);
}

grpc::Status LibraryService::ExportLibrary(grpc::ServerContext* context, const v1::ExportLibraryRequest* request,
                                           v1::ExportLibraryResponse* response) {
  return ServeUnary(auth_, api::kExportLibrary, *context, api_, &LibraryApi::ExportLibrary, *request, response);
}

grpc::Status LibraryService::ImportLibrary(grpc::ServerContext* context, const v1::ImportLibraryRequest* request,
                                           v1::LibraryVersion* response) {
  return ServeUnary(auth_, api::kImportLibrary, *context, api_, &LibraryApi::ImportLibrary, *request, response);
}

grpc::Status LibraryService::GetGrowthHistory(grpc::ServerContext* context, const v1::GetGrowthHistoryRequest* request,
                                              v1::GetGrowthHistoryResponse* response) {
  return ServeUnary(auth_, api::kGetGrowthHistory, *context, api_, &LibraryApi::GetGrowthHistory, *request, response);
}

}  // namespace comot::server
