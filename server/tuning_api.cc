#include "server/tuning_api.h"

#include "server/tuning_conversion.h"
#include "server/unary_call.h"

namespace comot::server {

grpc::Status TuningApi::Tune(const v1::TuneRequest& request, v1::TuneResponse* response) {
  Result<TuneRequest> tune = TuneRequestFromProto(request);
  if (!tune.ok()) return ToGrpcStatus(tune.status());
  return Answer(core_.tuning().Tune(*tune), response,
                [](const TuneOutcome& outcome, v1::TuneResponse* out) { ToProto(outcome, out); });
}

}  // namespace comot::server
