#include "server/tuning_service.h"

#include "server/live_tuning.h"
#include "server/tuning_conversion.h"
#include "server/types_conversion.h"
#include "server/unary_call.h"

namespace comot::server {
namespace {

using LiveStream = grpc::ServerReaderWriter<v1::TuneLiveServerMessage, v1::TuneLiveClientMessage>;

// The client's robots as LiveTuning sees them: proposals out, observed windows in.
class StreamedRobots final : public LiveTuningClient {
 public:
  explicit StreamedRobots(LiveStream& stream) : stream_(stream) {}

  bool Propose(const LiveProposal& proposal) override {
    v1::TuneLiveServerMessage message;
    ToProto(proposal, message.mutable_proposal());
    return stream_.Write(message);
  }

  Result<std::vector<TrajectoryFrame>> Observe(int step) override {
    v1::TuneLiveClientMessage message;
    if (!stream_.Read(&message)) {
      return Status::Cancelled("the client ended the session before answering step " + std::to_string(step));
    }
    if (!message.has_observation()) {
      return Status::InvalidArgument("expected the observation of step " + std::to_string(step) +
                                     "; start may be sent only once, first");
    }
    if (message.observation().step() != static_cast<std::uint32_t>(step)) {
      return Status::InvalidArgument("observation.step is " + std::to_string(message.observation().step()) +
                                     ", but the open proposal is step " + std::to_string(step));
    }
    return FramesFromProto(message.observation().frames());
  }

 private:
  LiveStream& stream_;
};

}  // namespace

grpc::Status TuningService::Tune(grpc::ServerContext* context, const v1::TuneRequest* request,
                                 v1::TuneResponse* response) {
  return ServeUnary(auth_, api::kTune, *context, api_, &TuningApi::Tune, *request, response);
}

grpc::Status TuningService::TuneLive(grpc::ServerContext* context, LiveStream* stream) {
  if (grpc::Status allowed = auth_.Check(api::kTuneLive.access, *context); !allowed.ok()) return allowed;
  v1::TuneLiveClientMessage first;
  if (!stream->Read(&first)) return grpc::Status(grpc::StatusCode::CANCELLED, "the client sent no start");
  if (!first.has_start()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "the first message of TuneLive must be start");
  }
  Result<LiveTuningStart> start = LiveStartFromProto(first.start());
  if (!start.ok()) return ToGrpcStatus(start.status());
  StreamedRobots robots(*stream);
  Result<LiveSession> result = RunLiveTuning(core_, *start, robots, observer_);
  if (!result.ok()) return ToGrpcStatus(result.status());
  v1::TuneLiveServerMessage last;
  ToProto(*result, last.mutable_result());
  stream->Write(last);
  return grpc::Status::OK;
}

}  // namespace comot::server
