// StreamTicker: one thread that gives every open long-lived call a regular turn (every `period`),
// in which it checks its time limits and looks for news it has no other way to hear of — a command
// for a connected gateway, a change of a watched job. A timer thread of our own rather than a
// grpc::Alarm per call: a stream registers once and unregisters before it is deleted, and a tick in
// progress finishes first, which is all the lifetime reasoning there is.
#pragma once

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <set>
#include <thread>

namespace comot::server {

class Tickable {
 public:
  virtual ~Tickable() = default;
  virtual void Tick(std::chrono::steady_clock::time_point now) = 0;
};

class StreamTicker {
 public:
  explicit StreamTicker(std::chrono::milliseconds period);
  StreamTicker(const StreamTicker&) = delete;
  StreamTicker& operator=(const StreamTicker&) = delete;
  ~StreamTicker();

  void Add(Tickable* stream);
  // After it returns no tick of `stream` runs or will run.
  void Remove(Tickable* stream);

 private:
  void Run();

  const std::chrono::milliseconds period_;
  std::mutex mutex_;  // held through a round of ticks
  std::condition_variable stop_;
  bool stopping_ = false;
  std::set<Tickable*> streams_;
  std::thread thread_;
};

}  // namespace comot::server
