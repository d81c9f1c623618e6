// StreamLimits: how many long-lived gRPC calls — Connect, Upload, WatchJob, TuneLive — may be open
// at once and how long one may wait for its client, so that neither many streams nor silent ones
// crowd out the other callers (issue 16). Callers with the token (gateways, uploaders) and anonymous
// ones (reads under --allow-anonymous-reads) are counted apart, so anonymous callers can never take
// the places gateways need.
//
// A call over its limit is refused with RESOURCE_EXHAUSTED naming the limit; nothing of it runs.
#pragma once

#include <chrono>
#include <mutex>

#include <grpcpp/support/status.h>

namespace comot::server {

struct StreamLimitOptions {
  int max_streams = 1000;           // open at once by callers with the token
  int max_anonymous_streams = 16;   // open at once by callers without it
  // How long a stream may keep the server waiting for the client's next message (a window of an
  // Upload, the register of a Connect, the observation a TuneLive proposal asked for); the
  // stream then ends with DEADLINE_EXCEEDED. Calls where the server is the one to speak next (a
  // connected gateway between runs, a WatchJob) are not idle.
  std::chrono::milliseconds idle_timeout{300'000};
  // How long one Upload or TuneLive may last in all (DEADLINE_EXCEEDED then). Connect and WatchJob
  // live as long as the gateway or the job; keep-alive pings end the ones whose peer vanished.
  std::chrono::milliseconds max_duration{6 * 3600'000};
};

class StreamLimits {
 public:
  // A place taken under a limit, given back when the slot is destroyed.
  class Slot {
   public:
    Slot() = default;
    Slot(Slot&& other) noexcept : limits_(other.limits_), anonymous_(other.anonymous_) { other.limits_ = nullptr; }
    Slot& operator=(Slot&& other) noexcept;
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    ~Slot() { Release(); }
    void Release();

   private:
    friend class StreamLimits;
    Slot(StreamLimits* limits, bool anonymous) : limits_(limits), anonymous_(anonymous) {}
    StreamLimits* limits_ = nullptr;
    bool anonymous_ = false;
  };

  explicit StreamLimits(StreamLimitOptions options) : options_(options) {}

  // A place for one more stream of `method` (for the message), or RESOURCE_EXHAUSTED.
  grpc::Status Admit(bool anonymous, const char* method, Slot* slot);

  int open(bool anonymous) const;
  const StreamLimitOptions& options() const { return options_; }

 private:
  const StreamLimitOptions options_;
  mutable std::mutex mutex_;
  int open_ = 0;
  int open_anonymous_ = 0;
};

}  // namespace comot::server
