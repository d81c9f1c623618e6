// `comotctl sphero encode|decode`: the Sphero API v2 codec (robot_gateways/sphero/api_v2) at the
// command line, for debugging a robot link — a command's bytes to compare with a BLE capture, and a
// capture's notifications (hex, split anywhere) back into packets with every field named.
#include <iostream>

#include "clients/comotctl/cli_support.h"
#include "clients/comotctl/commands.h"
#include "robot_gateways/sphero/api_v2/commands.h"
#include "robot_gateways/sphero/api_v2/reassembler.h"
#include "robot_gateways/sphero/api_v2/sensor_stream.h"

namespace comot::cli {
namespace {

using namespace comot::sphero;

struct EncodeOptions {
  std::string command;
  std::vector<std::string> values;
  int sequence = 0;
  std::string addressing = "default";  // default | none | target | target-source
};

struct DecodeOptions {
  std::vector<std::string> notifications;  // hex, one argument per notification
  std::string mask = "0x00010078";         // the streaming mask the robot was given
  std::string extended_mask = "0";
};

uint32_t ParseNumber(const std::string& text, const std::string& what, uint32_t max) {
  try {
    size_t used = 0;
    const unsigned long long value = std::stoull(text, &used, 0);
    if (used == text.size() && value <= max) return static_cast<uint32_t>(value);
  } catch (const std::exception&) {
  }
  throw CommandError(what + " '" + text + "' is not a number from 0 to " + std::to_string(max), 2);
}

// "8D 0A 13", "8d0a13" or "8d:0a:13".
std::vector<uint8_t> ParseHex(const std::string& text) {
  std::string digits;
  for (char c : text) {
    if (std::isxdigit(static_cast<unsigned char>(c))) {
      digits += c;
    } else if (c != ' ' && c != ':' && c != ',') {
      throw CommandError("'" + text + "' is not hex bytes: unexpected '" + std::string(1, c) + "'", 2);
    }
  }
  if (digits.size() % 2 != 0) throw CommandError("'" + text + "' has an odd number of hex digits", 2);
  std::vector<uint8_t> bytes;
  for (size_t i = 0; i < digits.size(); i += 2) bytes.push_back(static_cast<uint8_t>(std::stoul(digits.substr(i, 2), nullptr, 16)));
  return bytes;
}

Packet Build(const EncodeOptions& o) {
  const auto value = [&](size_t i, const std::string& what, uint32_t max) {
    if (i >= o.values.size()) throw CommandError(o.command + " needs " + what, 2);
    return ParseNumber(o.values[i], what, max);
  };
  const uint8_t seq = static_cast<uint8_t>(o.sequence);
  Packet packet;
  if (o.command == "wake") packet = Wake(seq);
  else if (o.command == "sleep") packet = Sleep(seq);
  else if (o.command == "battery") packet = GetBatteryVoltage(seq);
  else if (o.command == "drive") {
    packet = DriveWithHeading(seq, static_cast<uint8_t>(value(0, "SPEED (0-255)", 255)),
                              static_cast<uint16_t>(value(1, "HEADING (0-359)", 359)),
                              o.values.size() > 2 ? static_cast<uint8_t>(value(2, "FLAGS", 255)) : 0);
  } else if (o.command == "raw-motors") {
    packet = RawMotors(seq, static_cast<MotorMode>(value(0, "LEFT_MODE (0 off, 1 forward, 2 reverse)", 2)),
                       static_cast<uint8_t>(value(1, "LEFT_SPEED", 255)),
                       static_cast<MotorMode>(value(2, "RIGHT_MODE", 2)), static_cast<uint8_t>(value(3, "RIGHT_SPEED", 255)));
  } else if (o.command == "reset-yaw") packet = ResetYaw(seq);
  else if (o.command == "reset-locator") packet = ResetLocator(seq);
  else if (o.command == "locator-flags") packet = SetLocatorFlags(seq, static_cast<uint8_t>(value(0, "FLAGS", 255)));
  else if (o.command == "stream-mask") {
    packet = SetSensorStreamingMask(seq, static_cast<uint16_t>(value(0, "INTERVAL_MS", 65535)),
                                    static_cast<uint8_t>(value(1, "COUNT", 255)), value(2, "MASK", 0xFFFFFFFF));
  } else if (o.command == "extended-mask") packet = SetExtendedSensorStreamingMask(seq, value(0, "MASK", 0xFFFFFFFF));
  else throw CommandError("unknown command '" + o.command + "'", 2);
  if (o.addressing == "none") packet.target_id.reset(), packet.source_id.reset();
  if (o.addressing == "target") packet.source_id.reset(), packet.target_id = packet.target_id.value_or(kBoltSecondaryProcessor);
  if (o.addressing == "target-source") {
    packet.target_id = packet.target_id.value_or(kBoltSecondaryProcessor);
    packet.source_id = packet.source_id.value_or(kClientSourceId);
  }
  packet.flags = WireFlags(packet);
  return packet;
}

std::string FlagNames(uint8_t flags) {
  static const std::pair<uint8_t, const char*> kNames[] = {
      {kIsResponse, "response"},          {kRequestsResponse, "requests-response"},
      {kRequestsOnlyErrorResponse, "requests-error-response"}, {kResetsInactivityTimeout, "activity"},
      {kHasTargetId, "target"},           {kHasSourceId, "source"}};
  std::string out;
  for (const auto& [bit, name] : kNames) {
    if (flags & bit) out += (out.empty() ? "" : ",") + std::string(name);
  }
  return out;
}

nlohmann::json Describe(const Packet& p, uint32_t mask, uint32_t extended_mask) {
  nlohmann::json out = {{"flags", HexByte(p.flags)}, {"flag_names", FlagNames(p.flags)},
                        {"device_id", HexByte(p.device_id)}, {"command_id", HexByte(p.command_id)},
                        {"command", CommandName(p.device_id, p.command_id)}, {"sequence", p.sequence},
                        {"payload", HexBytes(p.payload)}};
  if (p.target_id) out["target_id"] = HexByte(*p.target_id);
  if (p.source_id) out["source_id"] = HexByte(*p.source_id);
  if (p.error_code) out["error"] = std::string(ErrorCodeName(*p.error_code));
  if (p.is_response() && p.device_id == kDevicePower && p.command_id == kPowerGetBatteryVoltage) {
    if (Result<double> volts = ParseBatteryVoltage(p); volts.ok()) out["battery_volts"] = *volts;
  }
  if (p.device_id == kDeviceSensor && p.command_id == kSensorStreamingData) {
    Result<SensorSample> sample = DecodeSensorStream(p, mask, extended_mask);
    if (!sample.ok()) {
      out["sensor_error"] = sample.status().message();
    } else {
      nlohmann::json values = nlohmann::json::object();
      const auto put = [&](const char* name, const std::optional<double>& v) {
        if (v) values[name] = *v;
      };
      put("yaw_degrees", sample->yaw), put("pitch_degrees", sample->pitch), put("roll_degrees", sample->roll);
      put("locator_x_m", sample->locator_x), put("locator_y_m", sample->locator_y);
      put("velocity_x_m_s", sample->velocity_x), put("velocity_y_m_s", sample->velocity_y);
      out["sensors"] = values;
    }
  }
  return out;
}

void Encode(const EncodeOptions& o, bool json) {
  const Packet packet = Build(o);
  const std::vector<uint8_t> bytes = sphero::Encode(packet);
  if (json) {
    nlohmann::json out = Describe(packet, 0, 0);
    out["bytes"] = HexBytes(bytes);
    std::cout << out.dump(2) << "\n";
  } else {
    std::cout << HexBytes(bytes) << "\n";
  }
}

void Decode(const DecodeOptions& o, bool json) {
  const uint32_t mask = ParseNumber(o.mask, "--mask", 0xFFFFFFFF);
  const uint32_t extended = ParseNumber(o.extended_mask, "--extended-mask", 0xFFFFFFFF);
  Reassembler reassembler;
  nlohmann::json packets = nlohmann::json::array();
  for (const std::string& notification : o.notifications) {
    for (const Packet& p : reassembler.Feed(ParseHex(notification))) packets.push_back(Describe(p, mask, extended));
  }
  const ReassemblerCounters& c = reassembler.counters();
  nlohmann::json problems = nlohmann::json::array();
  for (const std::string& problem : reassembler.recent_problems()) problems.push_back(problem);
  if (json) {
    std::cout << nlohmann::json{{"packets", packets},
                                {"bad_frames", c.bad_frames},
                                {"skipped_bytes", c.skipped_bytes},
                                {"partial_frame_bytes", reassembler.partial_frame_bytes()},
                                {"problems", problems}}
                     .dump(2)
              << "\n";
  } else {
    for (const nlohmann::json& p : packets) {
      std::cout << p["command"].get<std::string>() << " (DID " << p["device_id"].get<std::string>() << " CID "
                << p["command_id"].get<std::string>() << ") seq " << p["sequence"] << " flags "
                << p["flags"].get<std::string>() << " [" << p["flag_names"].get<std::string>() << "]";
      for (const char* key : {"target_id", "source_id", "error", "battery_volts"}) {
        if (p.contains(key)) std::cout << " " << key << " " << (p[key].is_string() ? p[key].get<std::string>() : p[key].dump());
      }
      if (p.contains("sensors")) std::cout << " sensors " << p["sensors"].dump();
      if (p.contains("sensor_error")) std::cout << " sensor_error " << p["sensor_error"].get<std::string>();
      std::cout << " payload [" << p["payload"].get<std::string>() << "]\n";
    }
    for (const nlohmann::json& problem : problems) std::cout << "problem: " << problem.get<std::string>() << "\n";
    if (reassembler.partial_frame_bytes() > 0) std::cout << "incomplete: " << reassembler.partial_frame_bytes() << " bytes of a frame\n";
  }
  if (packets.empty()) throw CommandError("no complete packet in the input", 4);
}

}  // namespace

void AddSpheroCommands(CLI::App& app, const GlobalOptions& global) {
  CLI::App* sphero = app.add_subcommand("sphero", "The Sphero API v2 codec: encode a command, decode notifications");
  sphero->require_subcommand(1);
  auto encode = std::make_shared<EncodeOptions>();
  CLI::App* enc = sphero->add_subcommand("encode", "Bytes of one command (hex), as the gateway writes them");
  enc->add_option("command", encode->command,
                  "wake, sleep, battery, drive SPEED HEADING [FLAGS], raw-motors LMODE LSPEED RMODE RSPEED, reset-yaw, "
                  "reset-locator, locator-flags F, stream-mask INTERVAL_MS COUNT MASK, extended-mask MASK")
      ->required();
  enc->add_option("values", encode->values, "The command's values (decimal or 0x hex)");
  enc->add_option("--seq", encode->sequence, "Sequence number 0-254")->check(CLI::Range(0, 254))->capture_default_str();
  enc->add_option("--addressing", encode->addressing, "default (as the Python client), none, target, target-source")
      ->check(CLI::IsMember({"default", "none", "target", "target-source"}))
      ->capture_default_str();
  enc->callback([encode, &global] { Encode(*encode, global.json); });

  auto decode = std::make_shared<DecodeOptions>();
  CLI::App* dec = sphero->add_subcommand("decode", "Packets in notifications (hex, one argument per notification)");
  dec->add_option("notifications", decode->notifications, "Hex bytes, e.g. '8D 0A 13 0D 00 D5 D8'")->required();
  dec->add_option("--mask", decode->mask, "Sensor streaming mask for async sensor data")->capture_default_str();
  dec->add_option("--extended-mask", decode->extended_mask, "Extended streaming mask")->capture_default_str();
  dec->callback([decode, &global] { Decode(*decode, global.json); });
}

}  // namespace comot::cli
