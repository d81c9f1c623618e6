// The one mapping from the core's comot::Status to the wire's grpc::Status. Codes map one to one
// (the HTTP front end then turns them into 400, 404, 409, 412, 499, 500 through status_codes.h);
// messages pass unchanged because the core writes them for users: they name the bad field.
#pragma once

#include <grpcpp/support/status.h>

#include "engine/common/status.h"

namespace comot::server {

grpc::Status ToGrpcStatus(const Status& status);

}  // namespace comot::server
