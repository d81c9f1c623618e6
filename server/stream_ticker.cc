#include "server/stream_ticker.h"

namespace comot::server {

StreamTicker::StreamTicker(std::chrono::milliseconds period) : period_(period), thread_([this] { Run(); }) {}

StreamTicker::~StreamTicker() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  stop_.notify_all();
  thread_.join();
}

void StreamTicker::Add(Tickable* stream) {
  std::lock_guard lock(mutex_);
  streams_.insert(stream);
}

void StreamTicker::Remove(Tickable* stream) {
  std::lock_guard lock(mutex_);
  streams_.erase(stream);
}

void StreamTicker::Run() {
  std::unique_lock lock(mutex_);
  while (!stop_.wait_for(lock, period_, [this] { return stopping_; })) {
    const auto now = std::chrono::steady_clock::now();
    for (Tickable* stream : streams_) stream->Tick(now);
  }
}

}  // namespace comot::server
