#include "server/tuning_service.h"

#include <condition_variable>

#include "server/live_tuning.h"
#include "server/tuning_conversion.h"
#include "server/types_conversion.h"
#include "server/unary_call.h"

namespace comot::server {
namespace {

// A TuneLive call: the reactor reads the start, then runs the session (RunLiveTuning, whose engine
// loop asks the robots step by step) on a thread of its own; each proposal is written to the stream
// and the session waits — with the idle clock running — for the observation the reactor reads.
class LiveReactor final : public StreamReactor<grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>>,
                          private LiveTuningClient {
 public:
  LiveReactor(StreamRuntime& streams, const Authenticator& auth, grpc::CallbackServerContext* context,
              ServiceCore& core, CoreObserver& observer)
      : StreamReactor(streams, auth, api::kTuneLive, context, /*time_limited=*/true), core_(core),
        observer_(observer) {
    if (refused()) return;
    {
      std::lock_guard lock(mutex_);
      ReadLocked();
    }
    BeginTicking();
  }

  void OnReadDone(bool ok) override {
    std::lock_guard lock(mutex_);
    ExpectClientLocked(false);
    ++received_;
    if (!ok) {
      client_ended_ = true;
    } else if (v1::TuneLiveClientMessage message; !ParseRaw(bytes_, &message)) {
      invalid_ = NotAValidMessage(api::kTuneLive, received_, message);
    } else if (!started_) {
      started_ = true;
      return StartLocked(message);
    } else {
      inbox_ = std::move(message);
    }
    if (!started_) {
      return EndLocked(invalid_.ok() ? grpc::Status(grpc::StatusCode::CANCELLED, "the client sent no start")
                                     : invalid_);
    }
    arrived_.notify_all();
  }

 private:
  void ReadLocked() {
    ExpectClientLocked(true);
    StartRead(&bytes_);
  }

  void StartLocked(const v1::TuneLiveClientMessage& first) {
    if (!first.has_start()) {
      return EndLocked(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "the first message of TuneLive must be start"));
    }
    Result<LiveTuningStart> start = LiveStartFromProto(first.start());
    if (!start.ok()) return EndLocked(ToGrpcStatus(start.status()));
    SpawnLocked([this, start = std::move(*start)] {
      Result<LiveSession> result = RunLiveTuning(core_, start, *this, observer_);
      std::lock_guard lock(mutex_);
      if (!result.ok()) return EndLocked(ToGrpcStatus(result.status()));
      v1::TuneLiveServerMessage last;
      ToProto(*result, last.mutable_result());
      SendLocked(last);
      EndLocked(grpc::Status::OK);
    });
  }

  bool Propose(const LiveProposal& proposal) override {
    v1::TuneLiveServerMessage message;
    ToProto(proposal, message.mutable_proposal());
    std::lock_guard lock(mutex_);
    if (ending_locked() || client_ended_) return false;
    SendLocked(message);
    ReadLocked();
    return true;
  }

  Result<std::vector<TrajectoryFrame>> Observe(int step) override {
    std::unique_lock lock(mutex_);
    arrived_.wait(lock, [this] { return inbox_ || client_ended_ || !invalid_.ok() || ending_locked(); });
    if (!invalid_.ok()) return Status::InvalidArgument(invalid_.error_message());
    if (!inbox_) {
      return Status::Cancelled("the client ended the session before answering step " + std::to_string(step));
    }
    const v1::TuneLiveClientMessage message = std::move(*inbox_);
    inbox_.reset();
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

  // A session waiting for an observation wakes to find the call over (a time limit, a cancel).
  void EndingLocked() override { arrived_.notify_all(); }
  void CancelledLocked() override {
    if (!started_) return EndLocked(grpc::Status(grpc::StatusCode::CANCELLED, "TuneLive was cancelled"));
    client_ended_ = true;
    arrived_.notify_all();
  }

  ServiceCore& core_;
  CoreObserver& observer_;
  grpc::ByteBuffer bytes_;
  int received_ = 0;
  bool started_ = false;
  bool client_ended_ = false;  // half-closed, gone or cancelled
  grpc::Status invalid_;       // a message that did not parse
  std::optional<v1::TuneLiveClientMessage> inbox_;  // the observation the session waits for
  std::condition_variable arrived_;
};

}  // namespace

grpc::Status TuningService::Tune(grpc::ServerContext* context, const v1::TuneRequest* request,
                                 v1::TuneResponse* response) {
  return ServeUnary(auth_, api::kTune, *context, api_, &TuningApi::Tune, *request, response);
}

grpc::ServerBidiReactor<grpc::ByteBuffer, grpc::ByteBuffer>* TuningService::TuneLive(
    grpc::CallbackServerContext* context) {
  return new LiveReactor(streams_, auth_, context, core_, observer_);
}

}  // namespace comot::server
