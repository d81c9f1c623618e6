// Checkpoints of a PPO learner: both networks, the exploration scale, both Adam states and the
// episode count. Episodes and minibatches draw from streams derived from (seed, episode index), so a
// learner resumed from a checkpoint continues exactly as the uninterrupted run would have.
#pragma once

#include <nlohmann/json.hpp>

#include "engine/common/status.h"
#include "engine/rl/ppo.h"

namespace comot {

nlohmann::json SaveCheckpoint(PpoLearner& learner);
// The learner must have been made with the same shapes (and, to continue the same run, seed).
Status LoadCheckpoint(const nlohmann::json& checkpoint, PpoLearner& learner);

}  // namespace comot
