// StreamReactor: what every long-lived gRPC call shares — Connect, Upload, WatchJob, TuneLive run on
// gRPC's callback API, so an open stream holds no thread while it waits for its client (issue 16:
// the synchronous server gave each one a thread and refused every caller at 16). This base is the
// call's life around the service's own logic:
//
//   admission: the token check for the method's access, then a place under StreamLimits (refused
//     calls finish at once with UNAUTHENTICATED or RESOURCE_EXHAUSTED);
//   writes: queued and sent one at a time (gRPC allows one in flight);
//   the end: End() finishes once the queued writes are out; EndNow() (time limits, the server
//     closing a session) cancels writes a client does not take;
//   time limits: the idle clock runs while the service says it waits for the client
//     (ExpectClient), the total clock for calls created `time_limited`, both checked on the
//     StreamTicker's turns, which also give the service TickLocked for its own polling;
//   blocking work (the store) goes to the WorkPool through PostWork, never onto gRPC's threads;
//   the object deletes itself once gRPC is done with the call and no posted work is left.
//
// Messages travel as raw bytes (the services register the raw callback methods) so that one that is
// not a valid message ends the call with INVALID_ARGUMENT saying so: gRPC's own parsing would end a
// stream as though the client had half-closed it.
//
// Everything marked Locked requires mutex_, which guards the service's state too. gRPC never runs a
// reaction inline from StartRead, StartWrite or Finish, so they are called with it held.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include <google/protobuf/message.h>
#include <grpcpp/server_context.h>
#include <grpcpp/support/byte_buffer.h>
#include <grpcpp/support/proto_buffer_reader.h>
#include <grpcpp/support/proto_buffer_writer.h>
#include <grpcpp/support/server_callback.h>

#include "server/api_methods.h"
#include "server/auth.h"
#include "server/stream_limits.h"
#include "server/stream_ticker.h"
#include "server/work_pool.h"

namespace comot::server {

// What the long-lived calls share; it must outlive the gRPC server (Comotd owns it).
struct StreamRuntime {
  StreamRuntime(const StreamLimitOptions& options, int work_threads)
      : limits(options), ticker(TickPeriod(options)), work(work_threads) {}

  // A turn often enough that a limit is kept to within a tenth of it (and a gateway's next command
  // goes out within 20 ms), rarely enough to cost nothing.
  static std::chrono::milliseconds TickPeriod(const StreamLimitOptions& options) {
    const auto shortest = std::min(options.idle_timeout, options.max_duration);
    return std::clamp(shortest / 10, std::chrono::milliseconds(1), std::chrono::milliseconds(20));
  }

  StreamLimits limits;
  StreamTicker ticker;
  WorkPool work;
};

// `message` from the bytes of a raw call; false for bytes that are not one.
bool ParseRaw(grpc::ByteBuffer& bytes, google::protobuf::Message* message);
grpc::ByteBuffer SerializeRaw(const google::protobuf::Message& message);
// INVALID_ARGUMENT for message `index` (1-based) of `method` that did not parse as `message`'s type.
grpc::Status NotAValidMessage(const ApiMethod& method, int index, const google::protobuf::Message& message);

template <typename Base>
class StreamReactor : public Base, private Tickable {
 public:
  void OnDone() override {
    if (ticking_) runtime_.ticker.Remove(this);
    std::unique_lock lock(mutex_);
    done_ = true;
    slot_.Release();
    ReleaseLocked(lock);
  }

  // gRPC may call it inline from TryCancel, with mutex_ held: the next turn acts on it.
  void OnCancel() override { cancelled_ = true; }

 protected:
  StreamReactor(StreamRuntime& runtime, const Authenticator& auth, const ApiMethod& method,
                grpc::CallbackServerContext* context, bool time_limited)
      : runtime_(runtime), method_(method), context_(context), time_limited_(time_limited),
        started_(std::chrono::steady_clock::now()) {
    grpc::Status admitted = auth.Check(method.access, *context, method.name);
    if (admitted.ok()) {
      admitted = runtime.limits.Admit(!auth.PresentsToken(*context), method.name.data(), &slot_);
    }
    if (!admitted.ok()) {
      std::lock_guard lock(mutex_);
      EndLocked(std::move(admitted));
    }
  }

  // The derived constructor's last step: from here on the call gets its turns.
  void BeginTicking() {
    if (refused()) return;
    ticking_ = true;
    runtime_.ticker.Add(this);
  }
  bool refused() const { return finished_ && !ticking_; }

  void ExpectClientLocked(bool expecting) {
    expecting_since_ = expecting ? std::optional(std::chrono::steady_clock::now()) : std::nullopt;
  }

  void SendLocked(const google::protobuf::Message& message) {
    if (ending_) return;
    outbox_.push_back(SerializeRaw(message));
    if (!writing_) StartNextWriteLocked();
  }
  size_t unsent_locked() const { return outbox_.size(); }

  void EndLocked(grpc::Status status) {
    if (ending_) return;
    ending_ = true;
    end_status_ = std::move(status);
    EndingLocked();
    if (!writing_) FinishLocked();
  }
  // Ends now, even while the client does not take what is being written.
  void EndNowLocked(grpc::Status status) {
    const bool was_ending = ending_;
    EndLocked(std::move(status));
    if (!was_ending && writing_) context_->TryCancel();
  }
  bool ending_locked() const { return ending_; }

  // Runs `task` on the work pool (or, when it may wait for long, on a thread of its own), without
  // mutex_; the reactor lives at least until it returns.
  void PostWorkLocked(std::function<void()> task) { runtime_.work.Post(HeldLocked(std::move(task))); }
  void SpawnLocked(std::function<void()> task) { runtime_.work.Spawn(HeldLocked(std::move(task))); }

  // The service's turn on each tick while the call is open and not ending.
  virtual void TickLocked(std::chrono::steady_clock::time_point) {}
  // The client cancelled (or gRPC did, at shutdown): by default the call ends; a service whose
  // pending read will fail anyway may let that read end it.
  virtual void CancelledLocked() {
    EndLocked(grpc::Status(grpc::StatusCode::CANCELLED, std::string(method_.name) + " was cancelled"));
  }
  // The call is ending (whoever ended it): a service with a thread waiting on the client wakes it.
  virtual void EndingLocked() {}
  // A time limit has passed (called on every turn until the call ends): by default it ends now; a
  // service may first finish what it holds.
  virtual void TimedOutLocked(grpc::Status status) { EndNowLocked(std::move(status)); }

  std::mutex mutex_;
  StreamRuntime& runtime_;
  const ApiMethod& method_;
  grpc::CallbackServerContext* const context_;

 private:
  void OnWriteDone(bool ok) {
    std::lock_guard lock(mutex_);
    writing_ = false;
    outbox_.pop_front();
    if (!ok) {
      outbox_.clear();
      EndLocked(grpc::Status(grpc::StatusCode::CANCELLED, std::string(method_.name) + ": the client went away"));
    }
    if (!outbox_.empty()) {
      StartNextWriteLocked();
    } else if (ending_ && !finished_) {
      FinishLocked();
    }
  }

  void StartNextWriteLocked() {
    if constexpr (requires(Base& base, const grpc::ByteBuffer* bytes) { base.StartWrite(bytes); }) {
      writing_ = true;
      this->StartWrite(&outbox_.front());
    }
  }

  void FinishLocked() {
    finished_ = true;
    this->Finish(end_status_);
  }

  void Tick(std::chrono::steady_clock::time_point now) override {
    std::lock_guard lock(mutex_);
    if (ending_) return;
    if (cancelled_) {
      CancelledLocked();
      return;
    }
    const StreamLimitOptions& limits = runtime_.limits.options();
    if (time_limited_ && now - started_ > limits.max_duration) {
      TimedOutLocked(grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                                  std::string(method_.name) + " lasted longer than this server allows (" +
                                      Seconds(limits.max_duration) + ", --stream-max-duration)"));
    } else if (expecting_since_ && now - *expecting_since_ > limits.idle_timeout) {
      TimedOutLocked(grpc::Status(grpc::StatusCode::DEADLINE_EXCEEDED,
                                  std::string(method_.name) + ": the client sent nothing for " +
                                      Seconds(limits.idle_timeout) + " while the server waited for it (" +
                                      "--stream-idle-timeout)"));
    } else {
      TickLocked(now);
    }
  }

  static std::string Seconds(std::chrono::milliseconds duration) {
    const double seconds = std::chrono::duration<double>(duration).count();
    std::string text = std::to_string(seconds);
    text.erase(text.find_last_not_of('0') + 1);
    if (text.back() == '.') text.pop_back();
    return text + " s";
  }

  std::function<void()> HeldLocked(std::function<void()> task) {
    ++holds_;
    return [this, task = std::move(task)] {
      task();
      std::unique_lock lock(mutex_);
      ReleaseLocked(lock);
    };
  }

  void ReleaseLocked(std::unique_lock<std::mutex>& lock) {
    if (--holds_ == 0 && done_) {
      lock.unlock();
      delete this;
    }
  }

  const bool time_limited_;
  const std::chrono::steady_clock::time_point started_;
  StreamLimits::Slot slot_;
  bool ticking_ = false;
  std::atomic<bool> cancelled_{false};
  int holds_ = 1;  // the call's own, given back in OnDone, and one per posted task
  bool done_ = false;
  std::optional<std::chrono::steady_clock::time_point> expecting_since_;
  std::deque<grpc::ByteBuffer> outbox_;  // the front is being written while writing_
  bool writing_ = false;
  bool ending_ = false;
  bool finished_ = false;
  grpc::Status end_status_;
};

}  // namespace comot::server
