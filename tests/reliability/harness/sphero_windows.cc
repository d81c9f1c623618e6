#include "tests/reliability/harness/sphero_windows.h"

#include <algorithm>
#include <iterator>

#include "contract/types_conversion.h"
#include "robot_gateways/sphero/sphero_swarm.h"

namespace comot::reliability {

std::vector<v1::Behaviour> Presets(const std::vector<v1::Behaviour>& behaviours) {
  std::vector<v1::Behaviour> presets;
  std::copy_if(behaviours.begin(), behaviours.end(), std::back_inserter(presets),
               [](const v1::Behaviour& b) { return b.origin() == v1::BEHAVIOUR_ORIGIN_PRESET; });
  return presets;
}

v1::TelemetryWindow RecordWindow(const v1::Behaviour& behaviour, int ticks, std::uint64_t seed) {
  v1::TelemetryWindow window;
  window.set_platform(behaviour.platform());
  window.set_behaviour_id(behaviour.id());
  SpheroSwarm swarm;
  swarm.Reset(seed);
  // Stored behaviours' parameters are complete, so the conversion cannot fail.
  const SwarmParams params = *contract::ParamsFromProto(behaviour.params(), "params");
  for (const TrajectoryFrame& frame : swarm.Run(params, ticks).frames) contract::ToProto(frame, window.add_frames());
  return window;
}

std::vector<v1::TelemetryWindow> OneWindowEach(const std::vector<v1::Behaviour>& behaviours,
                                               const std::string& gateway_id, int ticks) {
  std::vector<v1::TelemetryWindow> windows;
  for (const v1::Behaviour& behaviour : behaviours) {
    const std::uint64_t sequence = windows.size() + 1;
    windows.push_back(RecordWindow(behaviour, ticks, sequence));
    windows.back().set_gateway_id(gateway_id);
    windows.back().set_sequence(sequence);
  }
  return windows;
}

WindowTemplates::WindowTemplates(const std::vector<v1::Behaviour>& behaviours) {
  for (const v1::Behaviour& behaviour : behaviours) {
    templates_.push_back(RecordWindow(behaviour, kWindowTicks, templates_.size() + 1));
  }
}

v1::TelemetryWindow WindowTemplates::Window(const std::string& gateway_id, std::uint64_t sequence) const {
  v1::TelemetryWindow window = templates_[sequence % templates_.size()];
  window.set_gateway_id(gateway_id);
  window.set_sequence(sequence);
  return window;
}

}  // namespace comot::reliability
