// Sensor streaming by mask (docs/sphero-api-v2.md, "Sensor streaming"): the robot sends one
// big-endian float32 per set bit of the streaming mask, highest bit first, then one per set bit of
// the extended mask, in an async packet DID 0x18 CID 0x02. The packet does not say which mask
// produced it, so the decoder is given the masks the gateway configured, and it refuses a payload
// whose length does not match them rather than assign values to the wrong quantities.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "engine/common/status.h"
#include "robot_gateways/sphero/api_v2/packet.h"

namespace comot::sphero {

// Streaming-mask bits with a named field in SensorSample. Other set bits still take one value each.
inline constexpr uint32_t kSensorMaskPitch = 0x00040000;
inline constexpr uint32_t kSensorMaskRoll = 0x00020000;
inline constexpr uint32_t kSensorMaskYaw = 0x00010000;
inline constexpr uint32_t kSensorMaskAccelerometerX = 0x00008000;
inline constexpr uint32_t kSensorMaskAccelerometerY = 0x00004000;
inline constexpr uint32_t kSensorMaskAccelerometerZ = 0x00002000;
inline constexpr uint32_t kSensorMaskLocatorX = 0x00000040;
inline constexpr uint32_t kSensorMaskLocatorY = 0x00000020;
inline constexpr uint32_t kSensorMaskVelocityX = 0x00000010;
inline constexpr uint32_t kSensorMaskVelocityY = 0x00000008;

// What the gateway streams: yaw, locator x/y, velocity x/y (0x00010078).
inline constexpr uint32_t kSensorMaskPose = kSensorMaskYaw | kSensorMaskLocatorX | kSensorMaskLocatorY |
                                            kSensorMaskVelocityX | kSensorMaskVelocityY;

struct SensorSample {
  std::optional<double> pitch, roll, yaw;            // degrees
  std::optional<double> locator_x, locator_y;        // m; x to the right, y forward at the last reset
  std::optional<double> velocity_x, velocity_y;      // m/s
  std::optional<double> accel_x, accel_y, accel_z;   // as the robot reports them
  std::vector<float> values;  // every value as received, mask values then extended-mask values
};

// The set bits of `mask`, highest first: the order of their values on the wire.
std::vector<uint32_t> SetBitsHighestFirst(uint32_t mask);

// Decodes a DID 0x18 CID 0x02 packet streamed under `mask` and `extended_mask`. INVALID_ARGUMENT
// for another DID/CID or a payload whose length is not 4 bytes per set bit.
Result<SensorSample> DecodeSensorStream(const Packet& async_packet, uint32_t mask, uint32_t extended_mask);

}  // namespace comot::sphero
