#include "robot_gateways/sphero/ble/bluez_transport.h"

#include <sdbus-c++/sdbus-c++.h>

#include <algorithm>
#include <cctype>
#include <condition_variable>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "robot_gateways/sphero/api_v2/commands.h"
#include "robot_gateways/sphero/api_v2/reassembler.h"

namespace comot::sphero {
namespace {

constexpr char kBluezName[] = "org.bluez";
constexpr char kObjectManagerInterface[] = "org.freedesktop.DBus.ObjectManager";
constexpr char kPropertiesInterface[] = "org.freedesktop.DBus.Properties";
constexpr char kAdapterInterface[] = "org.bluez.Adapter1";
constexpr char kDeviceInterface[] = "org.bluez.Device1";
constexpr char kServiceInterface[] = "org.bluez.GattService1";
constexpr char kCharacteristicInterface[] = "org.bluez.GattCharacteristic1";
constexpr char kErrorInProgress[] = "org.bluez.Error.InProgress";

// docs/sphero-api-v2.md, "GATT".
constexpr char kApiCharacteristicUuid[] = "00010002-574f-4f20-5370-6865726f2121";
constexpr char kHandshakeCharacteristicUuid[] = "00020005-574f-4f20-5370-6865726f2121";
constexpr std::string_view kHandshake = "usetheforce...band";
constexpr size_t kWriteChunkBytes = 20;  // ATT payload at the default MTU
// The Wake that proves the handshake took uses the last command sequence number, which a gateway
// counting from 0 reaches last; its answer never leaves the transport anyway.
constexpr uint8_t kProbeSequence = 254;

constexpr std::chrono::seconds kMethodTimeout{5};   // calls without a timeout of their own
constexpr std::chrono::seconds kCleanupTimeout{2};  // Disconnect after a failed attempt

using Clock = std::chrono::steady_clock;
using PropertyMap = std::map<std::string, sdbus::Variant>;
using InterfaceMap = std::map<std::string, PropertyMap>;
using ManagedObjects = std::map<sdbus::ObjectPath, InterfaceMap>;

// Set while the event-loop thread runs listeners (and so the robot's handlers): the calls that wait
// for that thread must refuse to run there.
thread_local bool t_in_transport_handler = false;

std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

std::string Describe(const sdbus::Error& error) { return error.getName() + ": " + error.getMessage(); }

std::string SecondsText(std::chrono::milliseconds duration) {
  std::ostringstream text;
  text << static_cast<double>(duration.count()) / 1000.0 << " s";
  return text.str();
}

std::string Label(const DiscoveredBolt& robot) {
  return robot.name.empty() ? robot.address : robot.name + " (" + robot.address + ")";
}

std::string AdapterName(const std::string& adapter_path) { return adapter_path.substr(adapter_path.rfind('/') + 1); }

template <typename T>
std::optional<T> Property(const PropertyMap& properties, const char* name) {
  auto it = properties.find(name);
  if (it == properties.end() || !it->second.containsValueOfType<T>()) return std::nullopt;
  return it->second.get<T>();
}

Status StatusWithCode(Status::Code code, std::string message) {
  switch (code) {
    case Status::Code::kOk: return Status::Ok();
    case Status::Code::kInvalidArgument: return Status::InvalidArgument(std::move(message));
    case Status::Code::kNotFound: return Status::NotFound(std::move(message));
    case Status::Code::kAlreadyExists: return Status::AlreadyExists(std::move(message));
    case Status::Code::kFailedPrecondition: return Status::FailedPrecondition(std::move(message));
    case Status::Code::kCancelled: return Status::Cancelled(std::move(message));
    case Status::Code::kInternal: break;
  }
  return Status::Internal(std::move(message));
}

Status CalledFromHandler(std::string_view what) {
  return Status::FailedPrecondition("BlueZ transport: " + std::string(what) +
                                    " called from a transport callback, whose event loop it would wait on");
}

// What the transport hears on the bus, handed to every interested party on the event-loop thread.
class BusListener {
 public:
  virtual ~BusListener() = default;
  virtual void OnPropertiesChanged(const std::string& /*path*/, const std::string& /*interface*/,
                                   const PropertyMap& /*changed*/) {}
  virtual void OnInterfacesAdded(const std::string& /*path*/, const InterfaceMap& /*interfaces*/) {}
  virtual void OnInterfacesRemoved(const std::string& /*path*/, const std::vector<std::string>& /*interfaces*/) {}
  // BlueZ left the bus, or the connection to the bus broke.
  virtual void OnBusLost(const std::string& /*why*/) {}
};

}  // namespace

// The connection and its three subscriptions, made once before the event loop starts: sdbus-c++
// adds a match rule with a blocking call, which must not race the loop thread for the socket.
class BluezTransport::Bus {
 public:
  static Result<std::shared_ptr<Bus>> Open(const std::string& address) {
    try {
      std::shared_ptr<Bus> bus(new Bus(address.empty() ? sdbus::createSystemBusConnection()
                                                       : sdbus::createSessionBusConnectionWithAddress(address)));
      bus->Subscribe();
      bus->loop_ = std::thread([raw = bus.get()] { raw->RunEventLoop(); });
      return bus;
    } catch (const sdbus::Error& error) {
      return Status::FailedPrecondition("BlueZ transport: cannot connect to " +
                                        (address.empty() ? std::string("the system bus") : "the bus at " + address) +
                                        ": " + Describe(error));
    }
  }

  ~Bus() {
    connection_->leaveEventLoop();
    if (loop_.joinable()) loop_.join();
    subscriptions_.clear();
  }

  void Add(std::shared_ptr<BusListener> listener) {
    std::lock_guard lock(mutex_);
    listeners_.push_back(std::move(listener));
  }

  void Remove(const BusListener* listener) {
    std::lock_guard lock(mutex_);
    std::erase_if(listeners_, [listener](const auto& entry) { return entry.get() == listener; });
  }

  // Blocking method call on org.bluez; throws sdbus::Error (callers turn it into their step's Status).
  template <typename... Args>
  sdbus::MethodReply Call(const std::string& path, const char* interface, const char* method,
                          std::chrono::microseconds timeout, const Args&... args) {
    ThrowIfLost();
    auto proxy = sdbus::createProxy(*connection_, kBluezName, path);
    auto call = proxy->createMethodCall(interface, method);
    if constexpr (sizeof...(args) > 0) (call << ... << args);
    return proxy->callMethod(call, timeout);
  }

  // Sends without waiting: usable from any thread, handlers included.
  void Send(const std::string& path, const char* interface, const char* method) {
    try {
      ThrowIfLost();
      auto proxy = sdbus::createProxy(*connection_, kBluezName, path);
      auto call = proxy->createMethodCall(interface, method);
      call.dontExpectReply();
      proxy->callMethod(call);
    } catch (const sdbus::Error&) {
      // Best effort: the link is being abandoned either way.
    }
  }

  ManagedObjects GetManagedObjects() {
    ManagedObjects objects;
    auto reply = Call("/", kObjectManagerInterface, "GetManagedObjects", kMethodTimeout);
    reply >> objects;
    return objects;
  }

 private:
  explicit Bus(std::unique_ptr<sdbus::IConnection> connection) : connection_(std::move(connection)) {}

  // Our own thread rather than enterEventLoopAsync's: sdbus-c++ throws out of its loop when the
  // connection breaks (the bus daemon restarts or dies), and on its thread that ends the process.
  // Here it ends the loop instead: calls waiting for replies are failed, every listener hears of it,
  // and later calls fail at once.
  void RunEventLoop() {
    std::string reason;
    try {
      connection_->enterEventLoop();
      return;  // left by ~Bus
    } catch (const sdbus::Error& error) {
      reason = Describe(error);
    }
    {
      std::lock_guard lock(mutex_);
      lost_reason_ = reason;
    }
    // Once the connection is closing, sd-bus answers every pending call with an error.
    for (int round = 0; round < 1000; ++round) {
      try {
        if (!connection_->processPendingRequest()) break;
      } catch (const sdbus::Error&) {
        break;
      }
    }
    Dispatch([&](BusListener& listener) { listener.OnBusLost("the bus connection broke (" + reason + ")"); });
  }

  void ThrowIfLost() {
    std::lock_guard lock(mutex_);
    if (!lost_reason_.empty()) {
      throw sdbus::Error("org.freedesktop.DBus.Error.Disconnected", "bus connection lost: " + lost_reason_);
    }
  }

  void Subscribe() {
    subscriptions_.push_back(connection_->addMatch(
        "type='signal',sender='org.bluez',interface='org.freedesktop.DBus.Properties',member='PropertiesChanged'",
        [this](sdbus::Message& message) {
          std::string interface;
          PropertyMap changed;
          std::vector<std::string> invalidated;
          message >> interface >> changed >> invalidated;
          const std::string path = message.getPath();
          Dispatch([&](BusListener& listener) { listener.OnPropertiesChanged(path, interface, changed); });
        }));
    subscriptions_.push_back(connection_->addMatch(
        "type='signal',sender='org.bluez',interface='org.freedesktop.DBus.ObjectManager',path='/'",
        [this](sdbus::Message& message) {
          sdbus::ObjectPath path;
          message >> path;
          if (message.getMemberName() == "InterfacesAdded") {
            InterfaceMap interfaces;
            message >> interfaces;
            Dispatch([&](BusListener& listener) { listener.OnInterfacesAdded(path, interfaces); });
          } else if (message.getMemberName() == "InterfacesRemoved") {
            std::vector<std::string> interfaces;
            message >> interfaces;
            Dispatch([&](BusListener& listener) { listener.OnInterfacesRemoved(path, interfaces); });
          }
        }));
    subscriptions_.push_back(connection_->addMatch(
        "type='signal',sender='org.freedesktop.DBus',interface='org.freedesktop.DBus',member='NameOwnerChanged',"
        "arg0='org.bluez'",
        [this](sdbus::Message& message) {
          std::string name, old_owner, new_owner;
          message >> name >> old_owner >> new_owner;
          if (new_owner.empty()) {
            Dispatch([](BusListener& listener) { listener.OnBusLost("BlueZ (org.bluez) left the bus"); });
          }
        }));
  }

  template <typename F>
  void Dispatch(F&& deliver) {
    std::vector<std::shared_ptr<BusListener>> listeners;
    {
      std::lock_guard lock(mutex_);
      listeners = listeners_;
    }
    // The copies keep a listener alive while it runs, even if its link is destroyed meanwhile.
    const bool was_in_handler = t_in_transport_handler;
    t_in_transport_handler = true;
    for (auto& listener : listeners) {
      try {
        deliver(*listener);
      } catch (...) {
        // A malformed signal or a throwing handler must not take the event loop down with it.
      }
    }
    t_in_transport_handler = was_in_handler;
  }

  std::unique_ptr<sdbus::IConnection> connection_;
  std::vector<sdbus::Slot> subscriptions_;
  std::thread loop_;
  std::mutex mutex_;
  std::vector<std::shared_ptr<BusListener>> listeners_;
  std::string lost_reason_;  // set once the connection broke
};

namespace {

using Bus = BluezTransport::Bus;

// Drops a reference to the bus. Were it the last one, dropped inside a handler, the connection would
// have to join its own event-loop thread; another thread does that instead once the handler is done.
void ReleaseOffTheEventLoop(std::shared_ptr<Bus> bus) {
  if (!t_in_transport_handler) return;
  std::thread([last = std::move(bus)]() mutable { last.reset(); }).detach();
}

std::string WriteType(const std::vector<std::string>& flags) {
  return std::find(flags.begin(), flags.end(), "write-without-response") != flags.end() ? "command" : "request";
}

void WriteChunks(Bus& bus, const std::string& path, std::span<const uint8_t> bytes, const std::string& type,
                 std::chrono::microseconds timeout) {
  const PropertyMap options{{"type", sdbus::Variant(type)}};
  for (size_t offset = 0; offset < bytes.size(); offset += kWriteChunkBytes) {
    const auto chunk = bytes.subspan(offset, std::min(kWriteChunkBytes, bytes.size() - offset));
    bus.Call(path, kCharacteristicInterface, "WriteValue", timeout, std::vector<uint8_t>(chunk.begin(), chunk.end()),
             options);
  }
}

// ----- discovery -----

class DiscoverySession : public BusListener {
 public:
  explicit DiscoverySession(const DiscoveryRequest& request) : request_(request) {
    for (const auto& address : request.addresses) addresses_.insert(Lower(address));
    wanted_ = addresses_.empty() ? request.wanted : std::min(request.wanted, addresses_.size());
  }

  void SetAdapters(std::map<std::string, std::string> adapters) {  // path → name
    std::lock_guard lock(mutex_);
    adapters_ = std::move(adapters);
    for (auto& [path, device] : devices_) Consider(device, path);
  }

  void Learn(const std::string& path, const PropertyMap& properties) {
    std::lock_guard lock(mutex_);
    Update(path, properties);
  }

  void OnInterfacesAdded(const std::string& path, const InterfaceMap& interfaces) override {
    if (auto it = interfaces.find(kDeviceInterface); it != interfaces.end()) Learn(path, it->second);
  }

  void OnPropertiesChanged(const std::string& path, const std::string& interface, const PropertyMap& changed) override {
    if (interface != kDeviceInterface) return;
    std::lock_guard lock(mutex_);
    if (devices_.count(path) != 0) Update(path, changed);
  }

  void OnBusLost(const std::string& why) override {
    std::lock_guard lock(mutex_);
    lost_ = why;
    changed_.notify_all();
  }

  bool satisfied() const {
    std::lock_guard lock(mutex_);
    return matches_.size() >= wanted_;
  }

  void WaitUntilSatisfied(Clock::time_point deadline) {
    std::unique_lock lock(mutex_);
    changed_.wait_until(lock, deadline, [this] { return matches_.size() >= wanted_ || !lost_.empty(); });
  }

  std::string lost() const {
    std::lock_guard lock(mutex_);
    return lost_;
  }

  std::vector<DiscoveredBolt> matches() const {
    std::lock_guard lock(mutex_);
    return matches_;
  }

  // NOT_FOUND naming what was looked for, the matches and everything else seen.
  Status Shortfall(const std::vector<std::string>& adapter_names) const {
    std::lock_guard lock(mutex_);
    std::ostringstream message;
    message << "discovery: found " << matches_.size() << " of " << wanted_ << " BOLTs ";
    if (addresses_.empty()) {
      message << "named " << request_.name_prefix << "…";
    } else {
      message << "with addresses";
      for (size_t i = 0; i < request_.addresses.size(); ++i) message << (i == 0 ? " " : ", ") << request_.addresses[i];
    }
    message << " on";
    for (size_t i = 0; i < adapter_names.size(); ++i) message << (i == 0 ? " " : ", ") << adapter_names[i];
    message << " within " << SecondsText(request_.timeout);
    if (matches_.empty()) {
      message << " (none)";
    } else {
      message << ":";
      for (size_t i = 0; i < matches_.size(); ++i) message << (i == 0 ? " " : ", ") << Label(matches_[i]);
    }
    message << "; other devices seen:";
    bool any_other = false;
    for (const std::string& path : seen_order_) {
      const Device& device = devices_.at(path);
      if (device.matched) continue;
      message << (any_other ? ", " : " ") << (device.name.empty() ? device.address : device.name + " (" + device.address + ")");
      any_other = true;
    }
    if (!any_other) message << " none";
    return Status::NotFound(message.str());
  }

 private:
  struct Device {
    std::string address, name, adapter_path;
    bool recently_seen = false;  // an RSSI (in range during a discovery) or connected
    bool listed = false;         // in seen_order_
    bool matched = false;
  };

  void Update(const std::string& path, const PropertyMap& properties) {
    Device& device = devices_[path];
    if (auto address = Property<std::string>(properties, "Address")) device.address = *address;
    if (auto name = Property<std::string>(properties, "Name")) device.name = *name;
    if (auto adapter = Property<sdbus::ObjectPath>(properties, "Adapter")) device.adapter_path = *adapter;
    if (device.adapter_path.empty()) device.adapter_path = path.substr(0, path.rfind('/'));
    if (Property<int16_t>(properties, "RSSI")) device.recently_seen = true;
    if (Property<bool>(properties, "Connected").value_or(false)) device.recently_seen = true;
    Consider(device, path);
  }

  void Consider(Device& device, const std::string& path) {
    if (!adapters_ || adapters_->count(device.adapter_path) == 0 || !device.recently_seen || device.address.empty()) {
      return;
    }
    if (!device.listed) {
      device.listed = true;
      seen_order_.push_back(path);
    }
    const bool wanted = addresses_.empty() ? (!device.name.empty() && device.name.starts_with(request_.name_prefix))
                                           : addresses_.count(Lower(device.address)) != 0;
    if (wanted && !device.matched) {
      device.matched = true;
      matches_.push_back({device.address, device.name, adapters_->at(device.adapter_path)});
      changed_.notify_all();
    }
  }

  const DiscoveryRequest request_;
  std::set<std::string> addresses_;  // lower case
  size_t wanted_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::optional<std::map<std::string, std::string>> adapters_;  // unknown until GetManagedObjects
  std::map<std::string, Device> devices_;                       // by object path
  std::vector<std::string> seen_order_;
  std::vector<DiscoveredBolt> matches_;
  std::string lost_;  // why discovery cannot go on
};

// ----- one robot's link -----

// The state one connection attempt, and then its link, shares with the event-loop thread.
class LinkState : public BusListener {
 public:
  LinkState(DiscoveredBolt robot, std::string device_path, NotificationHandler on_notification,
            DisconnectHandler on_disconnect)
      : robot_(std::move(robot)),
        device_path_(std::move(device_path)),
        on_notification_(std::move(on_notification)),
        on_disconnect_(std::move(on_disconnect)) {}

  const DiscoveredBolt& robot() const { return robot_; }
  const std::string& device_path() const { return device_path_; }

  void OnPropertiesChanged(const std::string& path, const std::string& interface, const PropertyMap& changed) override {
    if (path == device_path_ && interface == kDeviceInterface) {
      if (Property<bool>(changed, "Connected") == false) return Lost("BlueZ reports the device disconnected");
      if (auto resolved = Property<bool>(changed, "ServicesResolved")) SetServicesResolved(*resolved);
      return;
    }
    if (interface != kCharacteristicInterface) return;
    if (auto value = Property<std::vector<uint8_t>>(changed, "Value")) {
      bool ours = false;
      {
        std::lock_guard lock(mutex_);
        ours = path == api_path_;
      }
      if (ours) OnValue(*value);
    }
  }

  void OnInterfacesRemoved(const std::string& path, const std::vector<std::string>& interfaces) override {
    if (path == device_path_ && std::find(interfaces.begin(), interfaces.end(), kDeviceInterface) != interfaces.end()) {
      Lost("BlueZ removed the device");
    }
  }

  void OnBusLost(const std::string& why) override { Lost(why); }

  void SetServicesResolved(bool resolved) {
    std::lock_guard lock(mutex_);
    services_resolved_ = resolved;
    changed_.notify_all();
  }

  void StartProbing(std::string api_path) {
    std::lock_guard lock(mutex_);
    api_path_ = std::move(api_path);
    if (stage_ == Stage::kConnecting) stage_ = Stage::kProbing;
  }

  // Empty once services are resolved; otherwise why not: `timed_out`, or the link's loss.
  std::optional<std::string> WaitForServices(Clock::time_point deadline, const std::string& timed_out) {
    std::unique_lock lock(mutex_);
    changed_.wait_until(lock, deadline, [this] { return services_resolved_ || stage_ == Stage::kDown; });
    if (stage_ == Stage::kDown) return "link lost: " + down_reason_;
    if (!services_resolved_) return timed_out;
    return std::nullopt;
  }

  std::optional<std::string> WaitForProbeAnswer(Clock::time_point deadline, const std::string& timed_out) {
    std::unique_lock lock(mutex_);
    changed_.wait_until(lock, deadline, [this] { return stage_ == Stage::kOpen || stage_ == Stage::kDown; });
    if (stage_ == Stage::kDown) return "link lost: " + down_reason_;
    if (stage_ != Stage::kOpen) return timed_out;
    return std::nullopt;
  }

  std::optional<std::string> down_reason() const {
    std::lock_guard lock(mutex_);
    if (stage_ != Stage::kDown) return std::nullopt;
    return down_reason_;
  }

  // No handler runs once this returns (unless called from one, which then is the last). True when
  // the link was still up, so the caller should disconnect it.
  bool Close() {
    bool was_up = false;
    {
      std::lock_guard lock(mutex_);
      closing_ = true;
      was_up = stage_ != Stage::kDown;
      stage_ = Stage::kDown;
      if (down_reason_.empty()) down_reason_ = "closed by the gateway";
      changed_.notify_all();
    }
    if (!t_in_transport_handler) std::lock_guard wait_for_handler(handler_mutex_);
    return was_up;
  }

 private:
  enum class Stage { kConnecting, kProbing, kOpen, kDown };

  void Lost(const std::string& reason) {
    {
      std::lock_guard lock(mutex_);
      if (stage_ == Stage::kDown) return;
      const bool was_open = stage_ == Stage::kOpen;
      stage_ = Stage::kDown;
      down_reason_ = reason;
      changed_.notify_all();
      if (!was_open) return;  // a failing attempt reports through Connect's result instead
    }
    std::lock_guard handler_lock(handler_mutex_);
    {
      std::lock_guard lock(mutex_);
      if (closing_) return;
    }
    if (on_disconnect_) on_disconnect_(Label(robot_) + ": link lost: " + reason);
  }

  void OnValue(const std::vector<uint8_t>& value) {
    std::span<const uint8_t> forward;
    {
      std::lock_guard lock(mutex_);
      if (stage_ == Stage::kProbing) {
        // Byte by byte, so whatever follows the probe's answer in the same notification is the
        // gateway's and is passed on.
        for (size_t i = 0; i < value.size() && stage_ == Stage::kProbing; ++i) {
          for (const Packet& packet : probe_reassembler_.Feed(std::span(value).subspan(i, 1))) {
            if (packet.is_response() && packet.device_id == kDevicePower && packet.command_id == kPowerWake &&
                packet.sequence == kProbeSequence) {
              stage_ = Stage::kOpen;
              forward = std::span(value).subspan(i + 1);
              changed_.notify_all();
              break;
            }
          }
        }
      } else if (stage_ == Stage::kOpen) {
        forward = value;
      }
    }
    if (forward.empty()) return;
    std::lock_guard handler_lock(handler_mutex_);
    {
      std::lock_guard lock(mutex_);
      if (closing_) return;
    }
    if (on_notification_) on_notification_(forward);
  }

  const DiscoveredBolt robot_;
  const std::string device_path_;
  const NotificationHandler on_notification_;
  const DisconnectHandler on_disconnect_;

  mutable std::mutex mutex_;
  std::condition_variable changed_;
  Stage stage_ = Stage::kConnecting;
  bool services_resolved_ = false;
  bool closing_ = false;
  std::string down_reason_;
  std::string api_path_;
  Reassembler probe_reassembler_;
  // Held while a handler runs, so Close can wait for it; only the event-loop thread takes it besides.
  std::mutex handler_mutex_;
};

class BluezLink : public BoltLink {
 public:
  BluezLink(std::shared_ptr<Bus> bus, std::shared_ptr<LinkState> state, std::string api_path, std::string write_type)
      : bus_(std::move(bus)), state_(std::move(state)), api_path_(std::move(api_path)), write_type_(std::move(write_type)) {}

  ~BluezLink() override {
    const bool was_up = state_->Close();
    bus_->Remove(state_.get());
    if (was_up) bus_->Send(state_->device_path(), kDeviceInterface, "Disconnect");
    ReleaseOffTheEventLoop(std::move(bus_));
  }

  Status Write(std::span<const uint8_t> packet) override {
    if (t_in_transport_handler) return CalledFromHandler(Label(robot()) + " write");
    // One packet's chunks must not interleave with another's.
    std::lock_guard lock(write_mutex_);
    if (auto reason = state_->down_reason()) {
      return Status::FailedPrecondition(Label(robot()) + ": write: link is down (" + *reason + ")");
    }
    try {
      WriteChunks(*bus_, api_path_, packet, write_type_, kMethodTimeout);
    } catch (const sdbus::Error& error) {
      return Status::FailedPrecondition(Label(robot()) + ": write: " + Describe(error));
    }
    return Status::Ok();
  }

  bool connected() const override { return !state_->down_reason().has_value(); }
  const DiscoveredBolt& robot() const override { return state_->robot(); }

 private:
  std::shared_ptr<Bus> bus_;
  const std::shared_ptr<LinkState> state_;
  const std::string api_path_;
  const std::string write_type_;
  std::mutex write_mutex_;
};

struct Characteristic {
  std::string path;
  std::vector<std::string> flags;
};

std::optional<Characteristic> FindCharacteristic(const ManagedObjects& objects, const std::string& device_path,
                                                 const std::string& uuid) {
  const std::string prefix = device_path + "/";
  for (const auto& [path, interfaces] : objects) {
    if (!std::string(path).starts_with(prefix)) continue;
    auto it = interfaces.find(kCharacteristicInterface);
    if (it == interfaces.end() || Lower(Property<std::string>(it->second, "UUID").value_or("")) != uuid) continue;
    return Characteristic{path, Property<std::vector<std::string>>(it->second, "Flags").value_or(std::vector<std::string>{})};
  }
  return std::nullopt;
}

std::string ServiceUuids(const ManagedObjects& objects, const std::string& device_path) {
  std::string list;
  for (const auto& [path, interfaces] : objects) {
    auto it = interfaces.find(kServiceInterface);
    if (!std::string(path).starts_with(device_path + "/") || it == interfaces.end()) continue;
    list += (list.empty() ? "" : ", ") + Property<std::string>(it->second, "UUID").value_or("?");
  }
  return list.empty() ? "none" : list;
}

struct Attempt {
  std::unique_ptr<BoltLink> link;
  Status status;
  bool retryable = true;
};

}  // namespace

BluezTransport::BluezTransport(std::shared_ptr<Bus> bus) : bus_(std::move(bus)) {}
BluezTransport::~BluezTransport() { ReleaseOffTheEventLoop(std::move(bus_)); }

Result<std::unique_ptr<BluezTransport>> BluezTransport::Open(std::string bus_address) {
  Result<std::shared_ptr<Bus>> bus = Bus::Open(bus_address);
  if (!bus.ok()) return bus.status();
  return std::unique_ptr<BluezTransport>(new BluezTransport(std::move(bus).value()));
}

Result<std::vector<DiscoveredBolt>> BluezTransport::Discover(const DiscoveryRequest& request) {
  if (t_in_transport_handler) return CalledFromHandler("Discover");
  const auto deadline = Clock::now() + request.timeout;
  // Listening starts before the snapshot, so no device falls between the two.
  auto session = std::make_shared<DiscoverySession>(request);
  bus_->Add(session);
  struct Unlisten {
    Bus& bus;
    const BusListener* listener;
    ~Unlisten() { bus.Remove(listener); }
  } unlisten{*bus_, session.get()};

  ManagedObjects objects;
  try {
    objects = bus_->GetManagedObjects();
  } catch (const sdbus::Error& error) {
    return Status::FailedPrecondition("discovery: cannot list BlueZ's objects: " + Describe(error));
  }
  std::map<std::string, std::string> adapters;  // path → name
  std::vector<std::string> present;
  for (const auto& [path, interfaces] : objects) {
    if (interfaces.count(kAdapterInterface) == 0) continue;
    const std::string name = AdapterName(path);
    present.push_back(name);
    const bool selected = request.adapters.empty() ||
                          std::any_of(request.adapters.begin(), request.adapters.end(),
                                      [&](const std::string& wanted) { return wanted == name || wanted == path; });
    if (selected) adapters.emplace(path, name);
  }
  if (adapters.empty()) {
    std::string message = "discovery: no Bluetooth adapter";
    for (size_t i = 0; i < request.adapters.size(); ++i) message += (i == 0 ? " " : ", ") + request.adapters[i];
    message += " (BlueZ has";
    for (size_t i = 0; i < present.size(); ++i) message += (i == 0 ? " " : ", ") + present[i];
    message += present.empty() ? " none)" : ")";
    return Status::NotFound(message);
  }
  std::vector<std::string> adapter_names;
  for (const auto& [path, name] : adapters) adapter_names.push_back(name);
  session->SetAdapters(adapters);
  for (const auto& [path, interfaces] : objects) {
    if (auto it = interfaces.find(kDeviceInterface); it != interfaces.end()) session->Learn(path, it->second);
  }

  if (!session->satisfied()) {
    std::vector<std::string> started;
    std::vector<std::string> failures;
    bool running = false;
    for (const auto& [path, name] : adapters) {
      try {
        bus_->Call(path, kAdapterInterface, "StartDiscovery", kMethodTimeout);
        started.push_back(path);
        running = true;
      } catch (const sdbus::Error& error) {
        if (error.getName() == kErrorInProgress) {
          running = true;  // another client of ours is discovering there already; not ours to stop
        } else {
          failures.push_back(name + ": " + Describe(error));
        }
      }
    }
    if (running) session->WaitUntilSatisfied(deadline);
    for (const std::string& path : started) {
      try {
        bus_->Call(path, kAdapterInterface, "StopDiscovery", kMethodTimeout);
      } catch (const sdbus::Error&) {
        // The adapter may have gone; nothing is left to undo.
      }
    }
    if (!running && !session->satisfied()) {
      std::string message = "discovery: cannot start on any adapter:";
      for (size_t i = 0; i < failures.size(); ++i) message += (i == 0 ? " " : "; ") + failures[i];
      return Status::FailedPrecondition(message);
    }
  }
  if (!session->satisfied() && !session->lost().empty()) {
    return Status::FailedPrecondition("discovery: " + session->lost());
  }
  if (!session->satisfied()) return session->Shortfall(adapter_names);
  return session->matches();
}

namespace {

Attempt ConnectOnce(const std::shared_ptr<Bus>& bus, const DiscoveredBolt& robot, const ConnectOptions& options,
                    const NotificationHandler& on_notification, const DisconnectHandler& on_disconnect) {
  const auto connect_deadline = Clock::now() + options.connect_timeout;
  std::string device_path;
  try {
    const ManagedObjects objects = bus->GetManagedObjects();
    for (const auto& [path, interfaces] : objects) {
      auto it = interfaces.find(kDeviceInterface);
      if (it == interfaces.end() || Lower(Property<std::string>(it->second, "Address").value_or("")) != Lower(robot.address)) {
        continue;
      }
      const std::string adapter = Property<sdbus::ObjectPath>(it->second, "Adapter").value_or(sdbus::ObjectPath{});
      if (robot.adapter.empty() || AdapterName(adapter) == robot.adapter || adapter == robot.adapter) {
        device_path = path;
        break;
      }
    }
  } catch (const sdbus::Error& error) {
    return {nullptr, Status::FailedPrecondition("connect: cannot list BlueZ's objects: " + Describe(error)), true};
  }
  if (device_path.empty()) {
    return {nullptr,
            Status::NotFound("connect: BlueZ knows no such device" +
                             (robot.adapter.empty() ? std::string() : " on " + robot.adapter) + " (discover it first)"),
            false};
  }

  auto state = std::make_shared<LinkState>(robot, device_path, on_notification, on_disconnect);
  bus->Add(state);
  auto fail = [&](Status status, bool retryable) {
    state->Close();
    bus->Remove(state.get());
    try {
      bus->Call(device_path, kDeviceInterface, "Disconnect", kCleanupTimeout);
    } catch (const sdbus::Error&) {
      // Not connected (any more) is what we want.
    }
    return Attempt{nullptr, std::move(status), retryable};
  };
  auto remaining = [](Clock::time_point deadline) {
    return std::max(std::chrono::microseconds(1000),
                    std::chrono::duration_cast<std::chrono::microseconds>(deadline - Clock::now()));
  };

  try {
    bus->Call(device_path, kDeviceInterface, "Connect", remaining(connect_deadline));
  } catch (const sdbus::Error& error) {
    return fail(Status::FailedPrecondition("connect: " + Describe(error)), true);
  }
  try {
    sdbus::Variant resolved;
    auto reply = bus->Call(device_path, kPropertiesInterface, "Get", remaining(connect_deadline),
                           std::string(kDeviceInterface), std::string("ServicesResolved"));
    reply >> resolved;
    if (resolved.containsValueOfType<bool>() && resolved.get<bool>()) state->SetServicesResolved(true);
  } catch (const sdbus::Error&) {
    // The PropertiesChanged signal will tell instead.
  }
  if (auto why = state->WaitForServices(connect_deadline, "not resolved within " + SecondsText(options.connect_timeout))) {
    return fail(Status::FailedPrecondition("services: " + *why), true);
  }

  ManagedObjects objects;
  try {
    objects = bus->GetManagedObjects();
  } catch (const sdbus::Error& error) {
    return fail(Status::FailedPrecondition("services: cannot list the GATT objects: " + Describe(error)), true);
  }
  const auto api = FindCharacteristic(objects, device_path, kApiCharacteristicUuid);
  if (!api) {
    return fail(Status::FailedPrecondition(std::string("not a BOLT: no API v2 characteristic ") +
                                           kApiCharacteristicUuid + " (services: " +
                                           ServiceUuids(objects, device_path) + ")"),
                false);
  }
  const auto handshake = FindCharacteristic(objects, device_path, kHandshakeCharacteristicUuid);
  if (!handshake) {
    return fail(Status::FailedPrecondition(std::string("not a BOLT: no handshake characteristic ") +
                                           kHandshakeCharacteristicUuid),
                false);
  }

  const auto handshake_deadline = Clock::now() + options.handshake_timeout;
  state->StartProbing(api->path);
  const std::vector<uint8_t> handshake_bytes(kHandshake.begin(), kHandshake.end());
  try {
    WriteChunks(*bus, handshake->path, handshake_bytes, WriteType(handshake->flags), remaining(handshake_deadline));
  } catch (const sdbus::Error& error) {
    return fail(Status::FailedPrecondition("handshake: " + Describe(error)), true);
  }
  try {
    bus->Call(api->path, kCharacteristicInterface, "StartNotify", remaining(handshake_deadline));
  } catch (const sdbus::Error& error) {
    return fail(Status::FailedPrecondition("notifications: StartNotify: " + Describe(error)), true);
  }
  const std::string api_write_type = WriteType(api->flags);
  try {
    WriteChunks(*bus, api->path, Encode(Wake(kProbeSequence)), api_write_type, remaining(handshake_deadline));
  } catch (const sdbus::Error& error) {
    return fail(Status::FailedPrecondition("handshake: wake: " + Describe(error)), true);
  }
  if (auto why = state->WaitForProbeAnswer(handshake_deadline,
                                            "no answer to wake within " + SecondsText(options.handshake_timeout))) {
    return fail(Status::FailedPrecondition("handshake: " + *why), true);
  }
  return {std::make_unique<BluezLink>(bus, state, api->path, api_write_type), Status::Ok(), false};
}

}  // namespace

Result<std::unique_ptr<BoltLink>> BluezTransport::Connect(const DiscoveredBolt& robot, const ConnectOptions& options,
                                                          NotificationHandler on_notification,
                                                          DisconnectHandler on_disconnect) {
  if (t_in_transport_handler) return CalledFromHandler("Connect");
  const int attempts = std::max(1, options.attempts);
  auto backoff = options.first_backoff;
  for (int attempt = 1;; ++attempt) {
    Attempt result = ConnectOnce(bus_, robot, options, on_notification, on_disconnect);
    if (result.link) return std::move(result.link);
    if (!result.retryable || attempt >= attempts) {
      const std::string tries = attempt > 1 ? " (after " + std::to_string(attempt) + " attempts)" : "";
      return StatusWithCode(result.status.code(), Label(robot) + ": " + result.status.message() + tries);
    }
    std::this_thread::sleep_for(backoff);
    backoff *= 2;
  }
}

}  // namespace comot::sphero
