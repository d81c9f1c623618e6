// libFuzzer target for everything of the codec that reads bytes from a robot (issue 14): one frame
// through Decode, the same bytes through a Reassembler in notifications of a size the input picks,
// and every packet that comes out through the sensor-stream decoder and back through Encode, which
// must reproduce it exactly. A crash, a sanitizer report, a hang or a broken round trip is a finding;
// the counts printed at exit are the "malformed frames survived".
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>

#include "robot_gateways/sphero/api_v2/packet.h"
#include "robot_gateways/sphero/api_v2/reassembler.h"
#include "robot_gateways/sphero/api_v2/sensor_stream.h"

namespace {

struct Totals {
  uint64_t inputs = 0, frames_rejected = 0, packets = 0, bad_frames = 0;
  ~Totals() {
    std::fprintf(stderr, "codec_fuzzer: %llu inputs; Decode rejected %llu; reassembled %llu packets, %llu bad frames\n",
                 static_cast<unsigned long long>(inputs), static_cast<unsigned long long>(frames_rejected),
                 static_cast<unsigned long long>(packets), static_cast<unsigned long long>(bad_frames));
  }
};
Totals totals;

void ExpectRoundTrip(const comot::sphero::Packet& packet) {
  if (packet.flags != comot::sphero::WireFlags(packet)) return;  // only such packets are Encode's inverse
  const std::vector<uint8_t> again = comot::sphero::Encode(packet);
  const comot::Result<comot::sphero::Packet> decoded = comot::sphero::Decode(again);
  if (!decoded.ok() || !(*decoded == packet)) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace comot::sphero;
  ++totals.inputs;
  const std::span<const uint8_t> bytes(data, size);
  const comot::Result<Packet> frame = Decode(bytes);
  if (frame.ok()) {
    ExpectRoundTrip(*frame);
  } else {
    ++totals.frames_rejected;
  }
  // The first byte picks the notification size (1–32 bytes), as BLE splits arbitrarily.
  const size_t chunk = size == 0 ? 1 : 1 + data[0] % 32;
  Reassembler reassembler(256, 2);
  for (size_t at = 0; at < size; at += chunk) {
    for (const Packet& packet : reassembler.Feed(bytes.subspan(at, std::min(chunk, size - at)))) {
      ++totals.packets;
      ExpectRoundTrip(packet);
      (void)DecodeSensorStream(packet, kSensorMaskPose, size > 1 ? data[1] : 0);
    }
  }
  totals.bad_frames += reassembler.counters().bad_frames;
  return 0;
}
