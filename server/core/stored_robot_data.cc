#include "server/core/stored_robot_data.h"

#include "engine/platform/trajectory_features.h"
#include "server/core/stored_frames.h"

namespace comot {
namespace {

bool Selected(const BehaviourRecord& behaviour, BehaviourSelection selection) {
  if (behaviour.label == "random") return true;
  return selection == BehaviourSelection::kLabelled && behaviour.label == "collective";
}

}  // namespace

Result<StoredRobotData> LoadStoredRobotData(Store& store, std::string_view platform, BehaviourSelection selection) {
  Result<std::vector<BehaviourRecord>> behaviours = store.ListBehaviours(platform);
  if (!behaviours.ok()) return behaviours.status();
  StoredRobotData out;
  for (const BehaviourRecord& behaviour : *behaviours) {
    if (!Selected(behaviour, selection)) continue;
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
