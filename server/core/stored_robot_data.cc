#include "server/core/stored_robot_data.h"

#include <array>
#include <span>
#include <string_view>

#include "engine/platform/trajectory_features.h"
#include "server/core/stored_frames.h"

namespace comot {
namespace {

constexpr std::array<std::string_view, 2> kLabelledLabels = {"random", "collective"};
constexpr std::array<std::string_view, 1> kRandomLabels = {"random"};

std::span<const std::string_view> LabelsOf(BehaviourSelection selection) {
  if (selection == BehaviourSelection::kLabelled) return kLabelledLabels;
  return kRandomLabels;
}

}  // namespace

Result<StoredRobotData> LoadStoredRobotData(Store& store, std::string_view platform, BehaviourSelection selection) {
  // Only the selected behaviours' windows are read, so the cost follows the library's data, not the
  // platform's telemetry (most of which may be unlabelled recordings).
  Result<std::vector<BehaviourRecord>> behaviours = store.ListBehavioursWithWindows(platform, LabelsOf(selection));
  if (!behaviours.ok()) return behaviours.status();
  StoredRobotData out;
  for (const BehaviourRecord& behaviour : *behaviours) {
    Result<std::vector<TelemetryWindow>> windows = store.ListWindows(platform, behaviour.id);
    if (!windows.ok()) return windows.status();
    if (windows->empty()) continue;
    RobotBehaviour robot{behaviour.name, behaviour.label == "collective", behaviour.params, {}};
    for (const TelemetryWindow& window : *windows) {
      Result<Trajectory> trajectory = DecodeWindowTrajectory(window);
      if (!trajectory.ok()) {
        return WithContext("stored window " + std::to_string(window.id) + ": ", trajectory.status());
      }
      const std::vector<double> rows = TrajectoryFeatures(*trajectory, behaviour.params);
      robot.raw_rows.insert(robot.raw_rows.end(), rows.begin(), rows.end());
    }
    out.windows += static_cast<std::int64_t>(windows->size());
    out.data.behaviours.push_back(std::move(robot));
    out.behaviour_ids.push_back(behaviour.id);
  }
  return out;
}

}  // namespace comot
