// WorkPool: a few threads for the blocking parts of long-lived gRPC calls — storing a stream's
// windows, reading a watched job — so the calls themselves (callback reactors, stream_reactor.h)
// never block gRPC's threads and no call holds a thread while it waits for its client.
//
// Tasks run in the order posted, each on some pool thread; a caller that needs its own tasks one at a
// time (a stream's batches, in order) posts the next only when the last has run. A task that waits
// for long — a live-tuning session, whose engine loop waits on the robots step by step — gets a
// thread of its own with Spawn instead, so it cannot hold up the pool (the stream limits bound how
// many). The destructor runs what is queued and joins every thread.
#pragma once

#include <condition_variable>
#include <deque>
#include <functional>
#include <list>
#include <mutex>
#include <thread>
#include <vector>

namespace comot::server {

class WorkPool {
 public:
  explicit WorkPool(int threads);
  WorkPool(const WorkPool&) = delete;
  WorkPool& operator=(const WorkPool&) = delete;
  ~WorkPool();

  void Post(std::function<void()> task);
  void Spawn(std::function<void()> task);

 private:
  struct Spawned {
    std::thread thread;
    bool finished = false;  // mutex_
  };

  void Serve();

  std::mutex mutex_;
  std::condition_variable posted_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
  std::list<Spawned> spawned_;
};

}  // namespace comot::server
