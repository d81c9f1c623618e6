#include "robot_gateways/sphero/api_v2/commands.h"

#include <string_view>
#include <utility>

namespace comot::sphero {
namespace {

Packet Command(uint8_t device_id, uint8_t command_id, uint8_t sequence, Addressing addressing,
               std::vector<uint8_t> payload = {}) {
  Packet packet;
  packet.target_id = addressing.target_id;
  packet.source_id = addressing.source_id;
  packet.device_id = device_id;
  packet.command_id = command_id;
  packet.sequence = sequence;
  packet.payload = std::move(payload);
  packet.flags = kCommandFlags;
  packet.flags = WireFlags(packet);
  return packet;
}

std::string_view KnownCommandName(uint8_t device_id, uint8_t command_id) {
  switch (device_id) {
    case kDevicePower:
      switch (command_id) {
        case kPowerWake: return "wake";
        case kPowerSleep: return "sleep";
        case kPowerGetBatteryVoltage: return "get battery voltage";
      }
      break;
    case kDeviceDrive:
      switch (command_id) {
        case kDriveWithHeading: return "drive with heading";
        case kDriveRawMotors: return "raw motors";
        case kDriveResetYaw: return "reset yaw";
      }
      break;
    case kDeviceSensor:
      switch (command_id) {
        case kSensorSetStreamingMask: return "set sensor streaming mask";
        case kSensorStreamingData: return "sensor streaming data";
        case kSensorSetExtendedStreamingMask: return "set extended sensor streaming mask";
        case kSensorResetLocator: return "reset locator";
        case kSensorSetLocatorFlags: return "set locator flags";
      }
      break;
  }
  return {};
}

std::string Address(uint8_t device_id, uint8_t command_id) {
  return "DID " + HexByte(device_id) + " CID " + HexByte(command_id);
}

}  // namespace

uint8_t NextSequence(uint8_t sequence) {
  return sequence >= kAsyncSequence - 1 ? 0 : static_cast<uint8_t>(sequence + 1);
}

Packet Wake(uint8_t sequence, Addressing addressing) { return Command(kDevicePower, kPowerWake, sequence, addressing); }

Packet Sleep(uint8_t sequence, Addressing addressing) {
  return Command(kDevicePower, kPowerSleep, sequence, addressing);
}

Packet GetBatteryVoltage(uint8_t sequence, Addressing addressing) {
  return Command(kDevicePower, kPowerGetBatteryVoltage, sequence, addressing);
}

Packet DriveWithHeading(uint8_t sequence, uint8_t speed, uint16_t heading_degrees, uint8_t drive_flags,
                        Addressing addressing) {
  std::vector<uint8_t> payload{speed};
  AppendU16(payload, static_cast<uint16_t>(heading_degrees % 360));
  payload.push_back(drive_flags);
  return Command(kDeviceDrive, kDriveWithHeading, sequence, addressing, std::move(payload));
}

Packet RawMotors(uint8_t sequence, MotorMode left_mode, uint8_t left_speed, MotorMode right_mode,
                 uint8_t right_speed, Addressing addressing) {
  return Command(kDeviceDrive, kDriveRawMotors, sequence, addressing,
                 {static_cast<uint8_t>(left_mode), left_speed, static_cast<uint8_t>(right_mode), right_speed});
}

Packet ResetYaw(uint8_t sequence, Addressing addressing) {
  return Command(kDeviceDrive, kDriveResetYaw, sequence, addressing);
}

Packet ResetLocator(uint8_t sequence, Addressing addressing) {
  return Command(kDeviceSensor, kSensorResetLocator, sequence, addressing);
}

Packet SetLocatorFlags(uint8_t sequence, uint8_t locator_flags, Addressing addressing) {
  return Command(kDeviceSensor, kSensorSetLocatorFlags, sequence, addressing, {locator_flags});
}

Packet SetSensorStreamingMask(uint8_t sequence, uint16_t interval_ms, uint8_t count, uint32_t mask,
                              Addressing addressing) {
  std::vector<uint8_t> payload;
  AppendU16(payload, interval_ms);
  payload.push_back(count);
  AppendU32(payload, mask);
  return Command(kDeviceSensor, kSensorSetStreamingMask, sequence, addressing, std::move(payload));
}

Packet SetExtendedSensorStreamingMask(uint8_t sequence, uint32_t extended_mask, Addressing addressing) {
  std::vector<uint8_t> payload;
  AppendU32(payload, extended_mask);
  return Command(kDeviceSensor, kSensorSetExtendedStreamingMask, sequence, addressing, std::move(payload));
}

std::string CommandName(uint8_t device_id, uint8_t command_id) {
  const std::string_view known = KnownCommandName(device_id, command_id);
  return known.empty() ? Address(device_id, command_id) : std::string(known);
}

bool IsResponseTo(const Packet& response, const Packet& command) {
  return response.is_response() && response.device_id == command.device_id &&
         response.command_id == command.command_id && response.sequence == command.sequence;
}

Status ResponseStatus(const Packet& response) {
  const std::string_view known = KnownCommandName(response.device_id, response.command_id);
  std::string command = "sphero ";
  if (!known.empty()) command += std::string(known) + " (";
  command += Address(response.device_id, response.command_id) + ", seq " + std::to_string(response.sequence);
  if (!known.empty()) command += ")";

  if (!response.is_response() || !response.error_code) {
    return Status::InvalidArgument(command + " is not a response (flags " + HexByte(response.flags) + ")");
  }
  const ErrorCode code = *response.error_code;
  if (code == ErrorCode::kSuccess) return Status::Ok();
  std::string message = command + " failed: " + std::string(ErrorCodeName(code)) + " (error " +
                        std::to_string(static_cast<int>(code)) + ")";
  switch (code) {
    case ErrorCode::kBadDeviceId:
    case ErrorCode::kBadCommandId:
    case ErrorCode::kBadDataLength:
    case ErrorCode::kBadParameterValue:
    case ErrorCode::kBadTargetId:
      return Status::InvalidArgument(std::move(message));
    case ErrorCode::kNotImplemented:
    case ErrorCode::kRestricted:
    case ErrorCode::kBusy:
    case ErrorCode::kTargetUnavailable:
      return Status::FailedPrecondition(std::move(message));
    case ErrorCode::kSuccess:
    case ErrorCode::kFailed:
      break;
  }
  return Status::Internal(std::move(message));
}

Result<double> ParseBatteryVoltage(const Packet& response) {
  if (response.device_id != kDevicePower || response.command_id != kPowerGetBatteryVoltage) {
    return Status::InvalidArgument("sphero battery voltage: expected a reply to " +
                                   Address(kDevicePower, kPowerGetBatteryVoltage) + ", got " +
                                   CommandName(response.device_id, response.command_id));
  }
  COMOT_RETURN_IF_ERROR(ResponseStatus(response));
  if (response.payload.size() != 2) {
    return Status::InvalidArgument("sphero battery voltage: expected 2 payload bytes, got " +
                                   std::to_string(response.payload.size()));
  }
  return ReadU16(response.payload, 0) / 100.0;
}

}  // namespace comot::sphero
