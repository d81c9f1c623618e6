// Builders for the API v2 commands the gateway sends a BOLT, and parsers for their replies
// (docs/sphero-api-v2.md, "Devices and commands used"). A builder returns a Packet that encodes to
// exactly the bytes of the Python client (flags 0x0A plus the addressing bits: 0x3A with target and
// source, 0x1A with a target only); nothing here does I/O or keeps sequence numbers, so the gateway
// decides when a command goes out and matches replies by DID, CID and SEQ itself.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "engine/common/status.h"
#include "robot_gateways/sphero/api_v2/packet.h"

namespace comot::sphero {

// Device ids (DID).
inline constexpr uint8_t kDeviceApiShell = 0x10;
inline constexpr uint8_t kDeviceSystemInfo = 0x11;
inline constexpr uint8_t kDevicePower = 0x13;
inline constexpr uint8_t kDeviceDrive = 0x16;
inline constexpr uint8_t kDeviceAnimatronics = 0x17;
inline constexpr uint8_t kDeviceSensor = 0x18;
inline constexpr uint8_t kDeviceConnection = 0x19;
inline constexpr uint8_t kDeviceIo = 0x1A;

// Command ids (CID), named after their device.
inline constexpr uint8_t kPowerSleep = 0x01;
inline constexpr uint8_t kPowerGetBatteryVoltage = 0x03;
inline constexpr uint8_t kPowerWake = 0x0D;
inline constexpr uint8_t kDriveRawMotors = 0x01;
inline constexpr uint8_t kDriveResetYaw = 0x06;
inline constexpr uint8_t kDriveWithHeading = 0x07;
inline constexpr uint8_t kSensorSetStreamingMask = 0x00;
inline constexpr uint8_t kSensorStreamingData = 0x02;  // async, robot to client
inline constexpr uint8_t kSensorSetExtendedStreamingMask = 0x0C;
inline constexpr uint8_t kSensorResetLocator = 0x13;
inline constexpr uint8_t kSensorSetLocatorFlags = 0x17;

// TID/SID bytes are (port << 4) | node.
inline constexpr uint8_t kBoltPrimaryProcessor = 0x11;
inline constexpr uint8_t kBoltSecondaryProcessor = 0x12;  // drive and sensors
inline constexpr uint8_t kClientSourceId = 0x01;           // what the Python client sends as SID

// The flags every builder sets: the robot answers each command, and any command counts as activity
// so a driving swarm does not fall asleep.
inline constexpr uint8_t kCommandFlags = kRequestsResponse | kResetsInactivityTimeout;

// Drive-with-heading flags.
inline constexpr uint8_t kDriveReverse = 0x01;
inline constexpr uint8_t kDriveBoost = 0x02;
inline constexpr uint8_t kDriveFastTurn = 0x04;
inline constexpr uint8_t kDriveLeftReverse = 0x08;
inline constexpr uint8_t kDriveRightReverse = 0x10;
inline constexpr uint8_t kDriveDrift = 0x20;

enum class MotorMode : uint8_t { kOff = 0, kForward = 1, kReverse = 2 };

// Which optional address bytes a command carries. The Python client sends a target and a source to
// the drive and sensor devices and neither to power; the JavaScript client sends a target only.
struct Addressing {
  std::optional<uint8_t> target_id;
  std::optional<uint8_t> source_id;

  static constexpr Addressing None() { return {}; }
  static constexpr Addressing TargetOnly(uint8_t target_id = kBoltSecondaryProcessor) { return {target_id, {}}; }
  static constexpr Addressing TargetAndSource(uint8_t target_id = kBoltSecondaryProcessor,
                                              uint8_t source_id = kClientSourceId) {
    return {target_id, source_id};
  }
};

// Sequence numbers run 0…254 and wrap, because 255 marks asynchronous messages.
uint8_t NextSequence(uint8_t sequence);

// Every builder takes the sequence first and the addressing last, defaulting as the Python client.
Packet Wake(uint8_t sequence, Addressing addressing = Addressing::None());
Packet Sleep(uint8_t sequence, Addressing addressing = Addressing::None());
Packet GetBatteryVoltage(uint8_t sequence, Addressing addressing = Addressing::None());
// `heading_degrees` is taken modulo 360: headings are circular and the robot accepts only 0…359.
Packet DriveWithHeading(uint8_t sequence, uint8_t speed, uint16_t heading_degrees, uint8_t drive_flags,
                        Addressing addressing = Addressing::TargetAndSource());
Packet RawMotors(uint8_t sequence, MotorMode left_mode, uint8_t left_speed, MotorMode right_mode,
                 uint8_t right_speed, Addressing addressing = Addressing::TargetAndSource());
Packet ResetYaw(uint8_t sequence, Addressing addressing = Addressing::TargetAndSource());
Packet ResetLocator(uint8_t sequence, Addressing addressing = Addressing::TargetAndSource());
Packet SetLocatorFlags(uint8_t sequence, uint8_t locator_flags, Addressing addressing = Addressing::TargetAndSource());
Packet SetSensorStreamingMask(uint8_t sequence, uint16_t interval_ms, uint8_t count, uint32_t mask,
                              Addressing addressing = Addressing::TargetAndSource());
Packet SetExtendedSensorStreamingMask(uint8_t sequence, uint32_t extended_mask,
                                      Addressing addressing = Addressing::TargetAndSource());

// "drive with heading" for the commands above, "DID 0x1A CID 0x04" for any other.
std::string CommandName(uint8_t device_id, uint8_t command_id);

// Whether `response` answers `command`: a response echoing its DID, CID and SEQ.
bool IsResponseTo(const Packet& response, const Packet& command);

// OK for a response with ERR success. Otherwise a Status naming the command and the error, e.g.
// "sphero drive with heading (DID 0x16 CID 0x07, seq 1) failed: bad parameter value (error 7)";
// INVALID_ARGUMENT when the robot found our request malformed (bad DID/CID/TID, length, value),
// FAILED_PRECONDITION when it could not act now (not implemented, restricted, busy, target
// unavailable), INTERNAL for "failed" and unknown codes. A packet that is no response is
// INVALID_ARGUMENT.
Status ResponseStatus(const Packet& response);

// The battery voltage in volts from a GetBatteryVoltage response (u16 hundredths of a volt).
Result<double> ParseBatteryVoltage(const Packet& response);

}  // namespace comot::sphero
