#include "server/work_pool.h"

#include <algorithm>

namespace comot::server {

WorkPool::WorkPool(int threads) {
  threads_.reserve(static_cast<size_t>(std::max(1, threads)));
  for (int i = 0; i < std::max(1, threads); ++i) threads_.emplace_back([this] { Serve(); });
}

WorkPool::~WorkPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  posted_.notify_all();
  for (std::thread& thread : threads_) thread.join();
  for (Spawned& spawned : spawned_) spawned.thread.join();
}

void WorkPool::Post(std::function<void()> task) {
  {
    std::lock_guard lock(mutex_);
    tasks_.push_back(std::move(task));
  }
  posted_.notify_one();
}

void WorkPool::Spawn(std::function<void()> task) {
  std::lock_guard lock(mutex_);
  for (auto it = spawned_.begin(); it != spawned_.end();) {
    if (it->finished) {
      it->thread.join();
      it = spawned_.erase(it);
    } else {
      ++it;
    }
  }
  Spawned& spawned = spawned_.emplace_back();
  spawned.thread = std::thread([this, &spawned, task = std::move(task)] {
    task();
    std::lock_guard done(mutex_);
    spawned.finished = true;
  });
}

void WorkPool::Serve() {
  while (true) {
    std::function<void()> task;
    {
      std::unique_lock lock(mutex_);
      posted_.wait(lock, [this] { return stopping_ || !tasks_.empty(); });
      if (tasks_.empty()) return;  // stopping, and everything queued has run
      task = std::move(tasks_.front());
      tasks_.pop_front();
    }
    task();
  }
}

}  // namespace comot::server
