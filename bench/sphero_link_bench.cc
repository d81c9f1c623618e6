// The Sphero link's figures (issue 14): API v2 encode / decode / reassembly throughput (Google
// Benchmark), and — with the Bluetooth build — the round trip of one command through the real BlueZ
// transport and the fake BlueZ on a private D-Bus (BM_CommandRoundTrip: write, the fake robot's
// answer as a notification, the session matching it). The ratio of a round trip to the BOLT's
// 250 ms control tick says how much of a tick one command costs.
#include <benchmark/benchmark.h>

#include <chrono>

#include "robot_gateways/sphero/api_v2/commands.h"
#include "robot_gateways/sphero/api_v2/reassembler.h"
#include "robot_gateways/sphero/api_v2/sensor_stream.h"
#ifdef COMOT_WITH_BLUETOOTH
#include "robot_gateways/sphero/ble/bluez_transport.h"
#include "robot_gateways/sphero/ble/fake_bluez.h"
#include "robot_gateways/sphero/ble/private_bus.h"
#include "robot_gateways/sphero/bolt/bolt_session.h"
#endif

namespace comot::sphero {
namespace {

void BM_EncodeDrive(benchmark::State& state) {
  uint8_t sequence = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(Encode(DriveWithHeading(sequence, 80, 271, 0)));
    sequence = NextSequence(sequence);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_EncodeDrive);

// A sensor packet of yaw, locator and velocity, as a BOLT streams ten a second.
std::vector<uint8_t> SensorFrame() {
  Packet packet;
  packet.flags = kResetsInactivityTimeout;
  packet.device_id = kDeviceSensor;
  packet.command_id = kSensorStreamingData;
  packet.sequence = kAsyncSequence;
  for (float value : {12.5f, 0.31f, -0.72f, 0.2f, 0.05f}) AppendFloat32(packet.payload, value);
  packet.flags = WireFlags(packet);
  return Encode(packet);
}

void BM_DecodeSensorStream(benchmark::State& state) {
  const std::vector<uint8_t> frame = SensorFrame();
  for (auto _ : state) {
    Result<Packet> packet = Decode(frame);
    benchmark::DoNotOptimize(DecodeSensorStream(*packet, kSensorMaskPose, 0));
  }
  state.SetItemsProcessed(state.iterations());
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(frame.size()));
}
BENCHMARK(BM_DecodeSensorStream);

// 1 000 sensor packets split into notifications of `range(0)` bytes.
void BM_ReassembleNotifications(benchmark::State& state) {
  std::vector<uint8_t> stream;
  for (int i = 0; i < 1000; ++i) {
    const std::vector<uint8_t> frame = SensorFrame();
    stream.insert(stream.end(), frame.begin(), frame.end());
  }
  const size_t chunk = static_cast<size_t>(state.range(0));
  for (auto _ : state) {
    Reassembler reassembler;
    size_t packets = 0;
    for (size_t at = 0; at < stream.size(); at += chunk) {
      packets += reassembler.Feed(std::span(stream).subspan(at, std::min(chunk, stream.size() - at))).size();
    }
    if (packets != 1000) state.SkipWithError("lost packets");
  }
  state.SetItemsProcessed(state.iterations() * 1000);
  state.SetBytesProcessed(state.iterations() * static_cast<int64_t>(stream.size()));
}
BENCHMARK(BM_ReassembleNotifications)->Arg(1)->Arg(7)->Arg(20);

#ifdef COMOT_WITH_BLUETOOTH
void BM_CommandRoundTrip(benchmark::State& state) {
  auto bus = testing::PrivateBus::Start();
  FakeBoltOptions robot;
  robot.address = "C8:1D:4F:2A:11:01";
  robot.name = "SB-0001";
  auto fake = testing::FakeBluez::Start((*bus)->address(), {robot});
  auto transport = BluezTransport::Open((*bus)->address());
  if (!bus.ok() || !fake.ok() || !transport.ok()) return state.SkipWithError("no private bus or fake BlueZ");
  DiscoveryRequest request;
  request.wanted = 1;
  auto found = (*transport)->Discover(request);
  if (!found.ok()) return state.SkipWithError(found.status().message().c_str());
  BoltSessionOptions options;
  options.packet_spacing = std::chrono::milliseconds(0);  // measure the link, not the BOLT's pacing
  BoltSession session(found->front(), options);
  auto link = (*transport)->Connect(
      found->front(), {}, [&](std::span<const uint8_t> bytes) { session.OnNotification(bytes); },
      [&](const std::string& why) { session.OnDisconnect(why); });
  if (!link.ok()) return state.SkipWithError(link.status().message().c_str());
  session.Attach(std::move(*link));
  const auto started = std::chrono::steady_clock::now();
  for (auto _ : state) {
    Result<Packet> answer = session.Call(GetBatteryVoltage(0));
    if (!answer.ok()) return state.SkipWithError(answer.status().message().c_str());
  }
  const double mean = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() /
                      static_cast<double>(state.iterations());
  state.counters["percent_of_a_tick"] = 100.0 * mean / 0.250;
}
BENCHMARK(BM_CommandRoundTrip)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(300);
#endif

}  // namespace
}  // namespace comot::sphero

BENCHMARK_MAIN();
