#include "robot_gateways/sphero/api_v2/sensor_stream.h"

#include <bit>
#include <string>

#include "robot_gateways/sphero/api_v2/commands.h"

namespace comot::sphero {
namespace {

std::string HexMask(uint32_t mask) {
  std::vector<uint8_t> bytes;
  AppendU32(bytes, mask);
  std::string text = "0x";
  for (uint8_t byte : bytes) text += HexByte(byte).substr(2);
  return text;
}

std::optional<double>* NamedField(SensorSample& sample, uint32_t bit) {
  switch (bit) {
    case kSensorMaskPitch: return &sample.pitch;
    case kSensorMaskRoll: return &sample.roll;
    case kSensorMaskYaw: return &sample.yaw;
    case kSensorMaskAccelerometerX: return &sample.accel_x;
    case kSensorMaskAccelerometerY: return &sample.accel_y;
    case kSensorMaskAccelerometerZ: return &sample.accel_z;
    case kSensorMaskLocatorX: return &sample.locator_x;
    case kSensorMaskLocatorY: return &sample.locator_y;
    case kSensorMaskVelocityX: return &sample.velocity_x;
    case kSensorMaskVelocityY: return &sample.velocity_y;
  }
  return nullptr;
}

}  // namespace

std::vector<uint32_t> SetBitsHighestFirst(uint32_t mask) {
  std::vector<uint32_t> bits;
  bits.reserve(static_cast<size_t>(std::popcount(mask)));
  while (mask != 0) {
    const uint32_t highest = std::bit_floor(mask);
    bits.push_back(highest);
    mask &= ~highest;
  }
  return bits;
}

Result<SensorSample> DecodeSensorStream(const Packet& async_packet, uint32_t mask, uint32_t extended_mask) {
  if (async_packet.device_id != kDeviceSensor || async_packet.command_id != kSensorStreamingData) {
    return Status::InvalidArgument("sphero sensor stream: expected DID 0x18 CID 0x02, got DID " +
                                   HexByte(async_packet.device_id) + " CID " + HexByte(async_packet.command_id));
  }
  const std::vector<uint32_t> bits = SetBitsHighestFirst(mask);
  const size_t value_count = bits.size() + static_cast<size_t>(std::popcount(extended_mask));
  const std::span<const uint8_t> payload = async_packet.payload;
  if (payload.size() != 4 * value_count) {
    return Status::InvalidArgument("sphero sensor stream: expected " + std::to_string(4 * value_count) +
                                   " payload bytes (" + std::to_string(value_count) + " float32 for mask " +
                                   HexMask(mask) + ", extended mask " + HexMask(extended_mask) + "), got " +
                                   std::to_string(payload.size()));
  }

  SensorSample sample;
  sample.values.reserve(value_count);
  for (size_t i = 0; i < value_count; ++i) sample.values.push_back(ReadFloat32(payload, 4 * i));
  for (size_t i = 0; i < bits.size(); ++i) {
    if (std::optional<double>* field = NamedField(sample, bits[i])) *field = sample.values[i];
  }
  return sample;
}

}  // namespace comot::sphero
