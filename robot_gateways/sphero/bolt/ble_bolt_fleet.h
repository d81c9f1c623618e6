// BleBoltFleet: real Sphero BOLTs as the lab controller's BoltFleet (bolt_fleet.h), over any
// BoltTransport (BlueZ in a lab, the fake BlueZ in CI). Opening it discovers and connects the
// robots, wakes them, refuses a robot whose battery is below the threshold (naming it), resets their
// yaw once — the lab aims them all the same way first, so headings share one frame — and starts the
// sensor stream (yaw, locator x/y, velocity x/y every `stream_interval`).
//
// A run starts where the robots stand: Place resets each locator there and reports the last known
// arena positions (the configured starts before the first run), so positions stay in one arena frame
// from run to run. Advance keeps the 0.25 s control period on the wall clock. A robot whose link
// drops, or whose stream goes silent, makes the fleet unhealthy — the run fails naming it and the
// others are stopped — while a background loop reconnects it with backoff; a reconnected robot is
// woken, streams again, and its yaw offset is restored so its headings stay in the shared frame.
// Between runs a keep-alive (a battery query, which also counts as activity) stops robots sleeping.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "robot_gateways/sphero/ble/bolt_transport.h"
#include "robot_gateways/sphero/bolt/bolt_session.h"
#include "robot_gateways/sphero/bolt_fleet.h"

namespace comot::sphero {

struct BleFleetOptions {
  DiscoveryRequest discovery;  // which robots: by address, or the first `wanted` named "SB-…"
  ConnectOptions connect;
  BoltSessionOptions session;
  std::vector<BoltStart> starts;  // where the lab placed them, arena m; empty: a row 0.5 m apart
  double min_battery_volts = 3.6;
  uint16_t stream_interval_ms = 100;
  std::chrono::milliseconds silent_after{1500};  // no sensor data for this long: the robot is lost
  std::chrono::milliseconds keep_alive{5000};
  double tick_seconds = 0.25;
};

class BleBoltFleet : public BoltFleet {
 public:
  // NOT_FOUND when fewer robots answer discovery than wanted; FAILED_PRECONDITION naming the robot
  // and the step for a connection, handshake, command or battery failure.
  static Result<std::unique_ptr<BleBoltFleet>> Open(std::shared_ptr<BoltTransport> transport, BleFleetOptions options);
  ~BleBoltFleet() override;  // stops the robots, ends the background loop

  size_t size() const override { return robots_.size(); }
  std::vector<BoltStart> Place(Rng& placement) override;
  std::vector<SpheroReport> Sense() override;
  void Drive(size_t robot, int speed, int heading_degrees) override;
  void Advance(double seconds) override;
  Status health() const override;
  void Stop() override;

  // Times a robot's link was re-established.
  int reconnects() const { return reconnects_; }
  const BoltSession& session(size_t robot) const { return *robots_.at(robot)->session; }

 private:
  struct Robot {
    std::unique_ptr<BoltSession> session;
    BoltStart start;              // arena position of the locator's (0, 0)
    BoltStart last_position;      // last known arena position
    double yaw_offset = 0.0;      // added to the robot's yaw, subtracted from commanded headings
    double last_yaw = 0.0;        // last known arena-frame yaw
    bool restore_yaw = false;     // after a reconnect: set yaw_offset from the first sample
    int drops_at_place = 0;       // the session's drops when the run began
  };

  BleBoltFleet(std::shared_ptr<BoltTransport> transport, BleFleetOptions options)
      : transport_(std::move(transport)), options_(std::move(options)) {}
  Status Connect(Robot& robot);
  // Wakes the robot, checks its battery and starts its stream.
  Status Prepare(Robot& robot);
  void Maintain();  // the background loop: reconnects and keep-alives

  const std::shared_ptr<BoltTransport> transport_;
  const BleFleetOptions options_;
  std::vector<std::unique_ptr<Robot>> robots_;
  mutable std::mutex mutex_;  // the robots' poses and offsets
  std::chrono::steady_clock::time_point next_tick_{};
  std::atomic<bool> running_{false};  // a run is under way: no keep-alives, no re-placement
  std::atomic<bool> stopping_{false};
  std::atomic<int> reconnects_{0};
  std::thread maintainer_;
};

}  // namespace comot::sphero
