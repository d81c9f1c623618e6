// The robot data a library is built from, read back from the store: every selected behaviour that has
// telemetry becomes a RobotBehaviour whose feature rows are the temporal features of its windows
// (decoded, in the order they were stored, with the behaviour's own radii). Rebuild and growth read
// the same way, so a library grown by a job and one rebuilt later from the same rows agree.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "engine/common/status.h"
#include "engine/transfer/robot_data.h"
#include "storage/store.h"

namespace comot {

enum class BehaviourSelection {
  kLabelled,    // random and collective (one-shot rebuild)
  kRandomOnly,  // where iterative growth starts
};

struct StoredRobotData {
  RobotDataset data;
  std::vector<std::int64_t> behaviour_ids;  // the stored behaviour of each data.behaviours entry
  std::int64_t windows = 0;                 // telemetry windows read
};

// Behaviours without windows are left out; an empty result is not an error here.
Result<StoredRobotData> LoadStoredRobotData(Store& store, std::string_view platform, BehaviourSelection selection);

}  // namespace comot
