#include "server/stream_limits.h"

#include <string>

namespace comot::server {

StreamLimits::Slot& StreamLimits::Slot::operator=(Slot&& other) noexcept {
  if (this != &other) {
    Release();
    limits_ = other.limits_;
    anonymous_ = other.anonymous_;
    other.limits_ = nullptr;
  }
  return *this;
}

void StreamLimits::Slot::Release() {
  if (limits_ == nullptr) return;
  std::lock_guard lock(limits_->mutex_);
  --(anonymous_ ? limits_->open_anonymous_ : limits_->open_);
  limits_ = nullptr;
}

grpc::Status StreamLimits::Admit(bool anonymous, const char* method, Slot* slot) {
  std::lock_guard lock(mutex_);
  int& open = anonymous ? open_anonymous_ : open_;
  const int limit = anonymous ? options_.max_anonymous_streams : options_.max_streams;
  if (open >= limit) {
    return grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                        std::string(method) + " refused: " + std::to_string(open) + " streams of " +
                            (anonymous ? "anonymous callers" : "callers with the token") +
                            " are open, the most this server allows (" +
                            (anonymous ? "--max-anonymous-streams" : "--max-streams") + ")");
  }
  ++open;
  *slot = Slot(this, anonymous);
  return grpc::Status::OK;
}

int StreamLimits::open(bool anonymous) const {
  std::lock_guard lock(mutex_);
  return anonymous ? open_anonymous_ : open_;
}

}  // namespace comot::server
