// BoltSession: one real BOLT over a BoltLink (ble/bolt_transport.h), speaking API v2
// (api_v2/, docs/sphero-api-v2.md): commands numbered 0…254 and matched to their responses, with a
// timeout and retries; fire-and-forget drive commands; packets to one robot spaced (≈ 75 ms for a
// BOLT) so its radio keeps up; notifications reassembled per robot and sensor streams decoded into
// the robot's latest state. Thread-safe; notifications arrive on the transport's thread.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "engine/common/status.h"
#include "robot_gateways/sphero/api_v2/packet.h"
#include "robot_gateways/sphero/api_v2/reassembler.h"
#include "robot_gateways/sphero/ble/bolt_transport.h"
#include "robot_gateways/sphero/sphero_bolt_model.h"

namespace comot::sphero {

struct BoltSessionOptions {
  std::chrono::milliseconds response_timeout{1000};
  int attempts = 3;                              // per command, a new sequence number each time
  std::chrono::milliseconds packet_spacing{75};  // between two packets to the same robot
};

// The robot's latest streamed state and when it arrived.
struct BoltSample {
  SpheroReport report;  // locator since its last reset, m; velocity m/s; yaw degrees
  std::chrono::steady_clock::time_point at;
};

class BoltSession {
 public:
  BoltSession(DiscoveredBolt robot, BoltSessionOptions options) : robot_(std::move(robot)), options_(options) {}

  // Attaches a (new) link; the robot's partial frame and pending commands from an old one are
  // dropped. The transport's callbacks must go to OnNotification / OnDisconnect.
  void Attach(std::unique_ptr<BoltLink> link);
  void OnNotification(std::span<const uint8_t> bytes);
  void OnDisconnect(const std::string& why);

  // Sends `command` (its sequence is assigned here) and waits for the response: the response, or
  // an error naming the robot and the command — its ERR code, "no response within 1 s" after the
  // attempts, or the lost link.
  Result<Packet> Call(Packet command);
  // Sends without waiting (drive commands every control tick). FAILED_PRECONDITION when the link is down.
  Status Send(Packet command);
  // The streaming configuration the robot was given, to decode its sensor packets.
  void ExpectStream(uint32_t mask, uint32_t extended_mask);

  std::optional<BoltSample> latest() const;
  // The first sample that arrives after `after`, waiting up to `timeout`: what the robot streams
  // once a command (a locator reset) has taken effect.
  std::optional<BoltSample> SampleAfter(std::chrono::steady_clock::time_point after, std::chrono::milliseconds timeout);
  // Empty while connected; why the link went down otherwise.
  std::optional<std::string> lost() const;
  // Times the link went down, and why the last time: a robot reconnected mid-run still lost it.
  int drops() const;
  std::string last_drop() const;
  bool attached() const;
  const DiscoveredBolt& robot() const { return robot_; }
  // "SB-1A2B (C8:1D:4F:2A:11:07)", as every message names the robot.
  std::string Name() const;
  // Time of the last packet sent, for keep-alives.
  std::chrono::steady_clock::time_point last_sent() const;
  ReassemblerCounters counters() const;

 private:
  // Numbers `command`, registers it as awaiting a response when `awaited`, and writes it. The state
  // lock is released for the write: the transport delivers notifications (which take that lock)
  // while a write is under way; writes to the robot are kept in order by their own lock.
  Status Transmit(std::unique_lock<std::mutex>& lock, Packet& command, bool awaited);

  const DiscoveredBolt robot_;
  const BoltSessionOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable answered_;
  std::mutex write_mutex_;
  std::shared_ptr<BoltLink> link_;
  std::optional<std::string> lost_ = std::string("not connected yet");
  int drops_ = 0;
  std::string last_drop_;
  Reassembler reassembler_;
  uint8_t next_sequence_ = 0;
  std::map<uint8_t, std::optional<Packet>> pending_;  // by sequence: the response once it came
  uint32_t mask_ = 0, extended_mask_ = 0;
  std::optional<BoltSample> latest_;
  std::chrono::steady_clock::time_point last_sent_{};
};

}  // namespace comot::sphero
