#include "robot_gateways/sphero/bolt/bolt_session.h"

#include <thread>

#include "robot_gateways/sphero/api_v2/commands.h"
#include "robot_gateways/sphero/api_v2/sensor_stream.h"

namespace comot::sphero {

std::string BoltSession::Name() const { return robot_.name + " (" + robot_.address + ")"; }

void BoltSession::Attach(std::unique_ptr<BoltLink> link) {
  std::lock_guard lock(mutex_);
  link_ = std::move(link);
  lost_.reset();
  reassembler_.DiscardPartialFrame();
  pending_.clear();
  latest_.reset();
  answered_.notify_all();
}

void BoltSession::OnNotification(std::span<const uint8_t> bytes) {
  std::lock_guard lock(mutex_);
  for (Packet& packet : reassembler_.Feed(bytes)) {
    if (packet.is_response()) {
      auto waiting = pending_.find(packet.sequence);
      if (waiting != pending_.end() && !waiting->second) waiting->second = std::move(packet);
      continue;
    }
    if (packet.device_id == kDeviceSensor && packet.command_id == kSensorStreamingData && mask_ != 0) {
      Result<SensorSample> sample = DecodeSensorStream(packet, mask_, extended_mask_);
      if (!sample.ok()) continue;  // a stream under an older mask, between reconfigurations
      BoltSample now{{}, std::chrono::steady_clock::now()};
      now.report.yaw_degrees = sample->yaw.value_or(latest_ ? latest_->report.yaw_degrees : 0.0);
      now.report.x = sample->locator_x.value_or(0.0);
      now.report.y = sample->locator_y.value_or(0.0);
      now.report.vx = sample->velocity_x.value_or(0.0);
      now.report.vy = sample->velocity_y.value_or(0.0);
      latest_ = now;
    }
  }
  answered_.notify_all();
}

void BoltSession::OnDisconnect(const std::string& why) {
  std::lock_guard lock(mutex_);
  if (!lost_) {
    lost_ = why.empty() ? std::string("the link dropped") : why;
    ++drops_;
    last_drop_ = *lost_;
  }
  answered_.notify_all();
}

Status BoltSession::Transmit(std::unique_lock<std::mutex>& lock, Packet& command, bool awaited) {
  const auto not_connected = [&] {
    return Status::FailedPrecondition(Name() + ": " + CommandName(command.device_id, command.command_id) +
                                      ": not connected (" + lost_.value_or("no link") + ")");
  };
  // A BOLT's radio drops packets that follow each other too closely.
  for (auto ready_at = last_sent_ + options_.packet_spacing; std::chrono::steady_clock::now() < ready_at;
       ready_at = last_sent_ + options_.packet_spacing) {
    if (lost_ || !link_) return not_connected();
    answered_.wait_until(lock, ready_at);
  }
  if (lost_ || !link_) return not_connected();
  command.sequence = next_sequence_;
  next_sequence_ = NextSequence(next_sequence_);
  last_sent_ = std::chrono::steady_clock::now();
  if (awaited) pending_[command.sequence].reset();
  const std::shared_ptr<BoltLink> link = link_;
  const std::vector<uint8_t> bytes = Encode(command);
  lock.unlock();
  Status written;
  {
    std::lock_guard write(write_mutex_);
    written = link->Write(bytes);
  }
  lock.lock();
  return written;
}

Result<Packet> BoltSession::Call(Packet command) {
  std::unique_lock lock(mutex_);
  const std::string what = Name() + ": " + CommandName(command.device_id, command.command_id);
  for (int attempt = 1; attempt <= options_.attempts; ++attempt) {
    const Status written = Transmit(lock, command, true);
    const uint8_t sequence = command.sequence;
    if (!written.ok()) {
      pending_.erase(sequence);
      return written;
    }
    answered_.wait_for(lock, options_.response_timeout, [&] {
      auto it = pending_.find(sequence);
      return lost_.has_value() || (it != pending_.end() && it->second.has_value());
    });
    auto it = pending_.find(sequence);
    std::optional<Packet> response = it != pending_.end() ? std::move(it->second) : std::nullopt;
    pending_.erase(sequence);
    if (lost_) return Status::FailedPrecondition(what + ": the link dropped (" + *lost_ + ")");
    if (response) {
      if (Status ok = ResponseStatus(*response); !ok.ok()) return WithContext(Name() + ": ", ok);
      return std::move(*response);
    }
  }
  return Status::FailedPrecondition(what + ": no response within " + std::to_string(options_.response_timeout.count()) +
                                    " ms, " + std::to_string(options_.attempts) + " attempts");
}

Status BoltSession::Send(Packet command) {
  std::unique_lock lock(mutex_);
  return Transmit(lock, command, false);
}

void BoltSession::ExpectStream(uint32_t mask, uint32_t extended_mask) {
  std::lock_guard lock(mutex_);
  mask_ = mask;
  extended_mask_ = extended_mask;
}

std::optional<BoltSample> BoltSession::latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

std::optional<BoltSample> BoltSession::SampleAfter(std::chrono::steady_clock::time_point after,
                                                  std::chrono::milliseconds timeout) {
  std::unique_lock lock(mutex_);
  answered_.wait_for(lock, timeout, [&] { return lost_.has_value() || (latest_ && latest_->at > after); });
  if (latest_ && latest_->at > after) return latest_;
  return std::nullopt;
}

std::optional<std::string> BoltSession::lost() const {
  std::lock_guard lock(mutex_);
  return lost_;
}

bool BoltSession::attached() const {
  std::lock_guard lock(mutex_);
  return link_ != nullptr && !lost_;
}

int BoltSession::drops() const {
  std::lock_guard lock(mutex_);
  return drops_;
}

std::string BoltSession::last_drop() const {
  std::lock_guard lock(mutex_);
  return last_drop_;
}

std::chrono::steady_clock::time_point BoltSession::last_sent() const {
  std::lock_guard lock(mutex_);
  return last_sent_;
}

ReassemblerCounters BoltSession::counters() const {
  std::lock_guard lock(mutex_);
  return reassembler_.counters();
}

}  // namespace comot::sphero
