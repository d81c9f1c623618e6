// MisdescribedSwarm: a swarm that registers under a changed description (another platform name, a
// wrong robot count) and otherwise runs as the swarm it wraps — how a test makes a real gateway that
// the server has to refuse.
#pragma once

#include <functional>
#include <memory>
#include <utility>

#include "engine/platform/swarm_platform.h"

namespace comot::gateway {

class MisdescribedSwarm : public SwarmPlatform {
 public:
  MisdescribedSwarm(std::unique_ptr<SwarmPlatform> swarm, const std::function<void(PlatformDescription&)>& change)
      : swarm_(std::move(swarm)), description_(swarm_->description()) {
    change(description_);
  }

  const PlatformDescription& description() const override { return description_; }
  void Reset(uint64_t seed) override { swarm_->Reset(seed); }
  Trajectory Run(const SwarmParams& params, int ticks) override { return swarm_->Run(params, ticks); }

 private:
  std::unique_ptr<SwarmPlatform> swarm_;
  PlatformDescription description_;
};

}  // namespace comot::gateway
