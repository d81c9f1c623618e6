// Telemetry windows as a Sphero gateway sends them — frames recorded from the simulated swarm
// (robot_gateways/sphero) under a stored behaviour's configuration — and a few of them reused by many
// streams: recording a window per message would measure the simulation, not the server.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "comot/v1/library.pb.h"
#include "comot/v1/telemetry.pb.h"

namespace comot::reliability {

// Ten control ticks a window, 2.5 s of Sphero time.
inline constexpr int kWindowTicks = 10;
// Ten seconds of Sphero time a window: what a first library is built from, as in the integration tests.
inline constexpr int kLibraryWindowTicks = 40;

// The platform's preset behaviours among `behaviours`.
std::vector<v1::Behaviour> Presets(const std::vector<v1::Behaviour>& behaviours);

// `ticks` frames of the simulated swarm (placed by `seed`) under `behaviour`, filed under it.
v1::TelemetryWindow RecordWindow(const v1::Behaviour& behaviour, int ticks, std::uint64_t seed);

// One window of each of `behaviours`, sequences 1, 2, … of `gateway_id`: what builds a first library.
std::vector<v1::TelemetryWindow> OneWindowEach(const std::vector<v1::Behaviour>& behaviours,
                                               const std::string& gateway_id, int ticks);

class WindowTemplates {
 public:
  // A window of `kWindowTicks` of each of `behaviours`.
  explicit WindowTemplates(const std::vector<v1::Behaviour>& behaviours);

  // Template `sequence` modulo their number, as window `sequence` of `gateway_id`.
  v1::TelemetryWindow Window(const std::string& gateway_id, std::uint64_t sequence) const;

 private:
  std::vector<v1::TelemetryWindow> templates_;
};

}  // namespace comot::reliability
