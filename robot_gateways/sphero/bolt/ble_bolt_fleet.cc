#include "robot_gateways/sphero/bolt/ble_bolt_fleet.h"

#include <cmath>
#include <cstdio>

#include "robot_gateways/sphero/api_v2/commands.h"
#include "robot_gateways/sphero/api_v2/sensor_stream.h"

namespace comot::sphero {
namespace {

constexpr auto kMaintainPoll = std::chrono::milliseconds(100);

}  // namespace

Result<std::unique_ptr<BleBoltFleet>> BleBoltFleet::Open(std::shared_ptr<BoltTransport> transport,
                                                         BleFleetOptions options) {
  Result<std::vector<DiscoveredBolt>> found = transport->Discover(options.discovery);
  if (!found.ok()) return found.status();
  std::unique_ptr<BleBoltFleet> fleet(new BleBoltFleet(std::move(transport), std::move(options)));
  const BleFleetOptions& o = fleet->options_;
  for (size_t i = 0; i < found->size() && i < o.discovery.wanted; ++i) {
    auto robot = std::make_unique<Robot>();
    robot->session = std::make_unique<BoltSession>((*found)[i], o.session);
    robot->start = i < o.starts.size() ? o.starts[i] : BoltStart{0.5 + 0.5 * static_cast<double>(i), 0.5};
    robot->last_position = robot->start;
    fleet->robots_.push_back(std::move(robot));
  }
  for (const std::unique_ptr<Robot>& robot : fleet->robots_) {
    COMOT_RETURN_IF_ERROR(fleet->Connect(*robot));
    COMOT_RETURN_IF_ERROR(fleet->Prepare(*robot));
    // Once, with the robots aimed alike: their headings share one frame from now on.
    Result<Packet> aimed = robot->session->Call(ResetYaw(0));
    if (!aimed.ok()) return aimed.status();
  }
  fleet->maintainer_ = std::thread([f = fleet.get()] { f->Maintain(); });
  return fleet;
}

BleBoltFleet::~BleBoltFleet() {
  Stop();
  stopping_ = true;
  if (maintainer_.joinable()) maintainer_.join();
}

Status BleBoltFleet::Connect(Robot& robot) {
  BoltSession* session = robot.session.get();
  Result<std::unique_ptr<BoltLink>> link = transport_->Connect(
      session->robot(), options_.connect, [session](std::span<const uint8_t> bytes) { session->OnNotification(bytes); },
      [session](const std::string& why) { session->OnDisconnect(why); });
  if (!link.ok()) return link.status();
  session->Attach(std::move(*link));
  return Status::Ok();
}

Status BleBoltFleet::Prepare(Robot& robot) {
  BoltSession& session = *robot.session;
  if (Result<Packet> woken = session.Call(Wake(0)); !woken.ok()) return woken.status();
  Result<Packet> battery = session.Call(GetBatteryVoltage(0));
  if (!battery.ok()) return battery.status();
  Result<double> volts = ParseBatteryVoltage(*battery);
  if (!volts.ok()) return Status::FailedPrecondition(session.Name() + ": battery: " + volts.status().message());
  if (*volts < options_.min_battery_volts) {
    char message[160];
    std::snprintf(message, sizeof message, ": battery %.2f V is below %.2f V; charge it before a run", *volts,
                  options_.min_battery_volts);
    return Status::FailedPrecondition(session.Name() + message);
  }
  // As the public Python client configures a BOLT: the mask without an interval, the extended mask,
  // then the mask with the interval.
  session.ExpectStream(kSensorMaskPose, 0);
  for (Packet command : {SetSensorStreamingMask(0, 0, 0, kSensorMaskPose), SetExtendedSensorStreamingMask(0, 0),
                         SetSensorStreamingMask(0, options_.stream_interval_ms, 0, kSensorMaskPose)}) {
    if (Result<Packet> done = session.Call(command); !done.ok()) return done.status();
  }
  return Status::Ok();
}

std::vector<BoltStart> BleBoltFleet::Place(Rng&) {
  std::vector<BoltStart> starts;
  for (const std::unique_ptr<Robot>& robot : robots_) {
    // Resetting the locator where the robot stands keeps the arena frame: (0, 0) is its last known position.
    if (Result<Packet> reset = robot->session->Call(ResetLocator(0)); reset.ok()) {
      // Samples from before the reset would place the robot twice as far from its start.
      robot->session->SampleAfter(std::chrono::steady_clock::now(), 3 * std::chrono::milliseconds(options_.stream_interval_ms));
      std::lock_guard lock(mutex_);
      robot->start = robot->last_position;
    }
    std::lock_guard lock(mutex_);
    robot->drops_at_place = robot->session->drops();
    starts.push_back(robot->start);
  }
  next_tick_ = std::chrono::steady_clock::now();
  return starts;
}

std::vector<SpheroReport> BleBoltFleet::Sense() {
  std::vector<SpheroReport> reports;
  std::lock_guard lock(mutex_);
  for (const std::unique_ptr<Robot>& robot : robots_) {
    SpheroReport report;
    if (std::optional<BoltSample> sample = robot->session->latest()) {
      report = sample->report;
      if (robot->restore_yaw) {
        robot->yaw_offset = robot->last_yaw - report.yaw_degrees;
        robot->restore_yaw = false;
      }
      report.yaw_degrees = WrapDegrees(report.yaw_degrees + robot->yaw_offset);
      robot->last_position = {robot->start.x + report.x, robot->start.y + report.y};
      robot->last_yaw = report.yaw_degrees;
    } else {
      report.x = robot->last_position.x - robot->start.x;
      report.y = robot->last_position.y - robot->start.y;
      report.yaw_degrees = robot->last_yaw;
    }
    reports.push_back(report);
  }
  return reports;
}

void BleBoltFleet::Drive(size_t robot, int speed, int heading_degrees) {
  Robot& r = *robots_.at(robot);
  double offset;
  {
    std::lock_guard lock(mutex_);
    offset = r.yaw_offset;
  }
  const int heading = static_cast<int>(std::lround(WrapDegrees(heading_degrees - offset))) % 360;
  // A failed send shows in health(): the link is down.
  (void)r.session->Send(DriveWithHeading(0, static_cast<uint8_t>(std::clamp(speed, 0, 255)),
                                         static_cast<uint16_t>(heading), 0));
}

void BleBoltFleet::Advance(double seconds) {
  running_ = true;
  const auto tick = std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(seconds));
  // A schedule more than a tick behind (the first tick of a run, a slow link) restarts from now
  // rather than running the missed ticks back to back.
  const auto now = std::chrono::steady_clock::now();
  next_tick_ = next_tick_ + tick < now ? now + tick : next_tick_ + tick;
  std::this_thread::sleep_until(next_tick_);
}

Status BleBoltFleet::health() const {
  const auto now = std::chrono::steady_clock::now();
  for (const std::unique_ptr<Robot>& robot : robots_) {
    const BoltSession& session = *robot->session;
    int drops_at_place;
    {
      std::lock_guard lock(mutex_);
      drops_at_place = robot->drops_at_place;
    }
    // Also when it is back already: the run has a gap where the robot was not driven.
    if (session.drops() > drops_at_place) {
      return Status::FailedPrecondition(session.Name() + " lost its Bluetooth link: " + session.last_drop() +
                                        (session.attached() ? " (reconnected since)" : ""));
    }
    const std::optional<BoltSample> sample = session.latest();
    if (!sample || now - sample->at > options_.silent_after) {
      return Status::FailedPrecondition(session.Name() + " sent no sensor data for " +
                                        std::to_string(options_.silent_after.count()) + " ms");
    }
  }
  return Status::Ok();
}

void BleBoltFleet::Stop() {
  running_ = false;
  for (const std::unique_ptr<Robot>& robot : robots_) {
    if (robot->session->attached()) (void)robot->session->Send(DriveWithHeading(0, 0, 0, 0));
  }
}

void BleBoltFleet::Maintain() {
  std::chrono::milliseconds backoff = options_.connect.first_backoff;
  auto next_attempt = std::chrono::steady_clock::now();
  while (!stopping_) {
    std::this_thread::sleep_for(kMaintainPoll);
    const auto now = std::chrono::steady_clock::now();
    for (const std::unique_ptr<Robot>& robot : robots_) {
      if (stopping_) return;
      BoltSession& session = *robot->session;
      if (session.lost()) {
        if (now < next_attempt) continue;
        if (Connect(*robot).ok() && Prepare(*robot).ok()) {
          std::lock_guard lock(mutex_);
          robot->restore_yaw = true;
          ++reconnects_;
          backoff = options_.connect.first_backoff;
        } else {
          backoff = std::min(backoff * 2, std::chrono::milliseconds(10'000));
          next_attempt = std::chrono::steady_clock::now() + backoff;
        }
      } else if (!running_ && now - session.last_sent() > options_.keep_alive) {
        (void)session.Call(GetBatteryVoltage(0));
      }
    }
  }
}

}  // namespace comot::sphero
