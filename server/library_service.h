// comot.v1.LibraryService over gRPC: every method checks the token for its access (api_methods.h)
// and calls the LibraryApi handler its HTTP twin calls too.
#pragma once

#include "comot/v1/library.grpc.pb.h"
#include "server/auth.h"
#include "server/library_api.h"

namespace comot::server {

class LibraryService final : public v1::LibraryService::Service {
 public:
  LibraryService(LibraryApi& api, const Authenticator& auth) : api_(api), auth_(auth) {}

  grpc::Status CreatePlatform(grpc::ServerContext* context, const v1::CreatePlatformRequest* request,
                              v1::Platform* response) override;
  grpc::Status ListPlatforms(grpc::ServerContext* context, const v1::ListPlatformsRequest* request,
                             v1::ListPlatformsResponse* response) override;
  grpc::Status GetPlatform(grpc::ServerContext* context, const v1::GetPlatformRequest* request,
                           v1::Platform* response) override;
  grpc::Status ListBehaviours(grpc::ServerContext* context, const v1::ListBehavioursRequest* request,
                              v1::ListBehavioursResponse* response) override;
  grpc::Status ListLibraryVersions(grpc::ServerContext* context, const v1::ListLibraryVersionsRequest* request,
                                   v1::ListLibraryVersionsResponse* response) override;
  grpc::Status GetLibraryVersion(grpc::ServerContext* context, const v1::GetLibraryVersionRequest* request,
                                 v1::LibraryVersion* response) override;
  grpc::Status RebuildLibrary(grpc::ServerContext* context, const v1::RebuildLibraryRequest* request,
                              v1::LibraryVersion* response) override;
  grpc::Status GrowLibrary(grpc::ServerContext* context, const v1::GrowLibraryRequest* request,
                           v1::Job* response) override;
  grpc::Status SetActiveVersion(grpc::ServerContext* context, const v1::SetActiveVersionRequest* request,
                                v1::SetActiveVersionResponse* response) override;
  grpc::Status ExportLibrary(grpc::ServerContext* context, const v1::ExportLibraryRequest* request,
                             v1::ExportLibraryResponse* response) override;
  grpc::Status ImportLibrary(grpc::ServerContext* context, const v1::ImportLibraryRequest* request,
                             v1::LibraryVersion* response) override;
  grpc::Status GetGrowthHistory(grpc::ServerContext* context, const v1::GetGrowthHistoryRequest* request,
                                v1::GetGrowthHistoryResponse* response) override;

 private:
  LibraryApi& api_;
  const Authenticator& auth_;
};

}  // namespace comot::server
