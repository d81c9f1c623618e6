// StoreTransaction: the Store's writes that a caller may combine into one atomic change through
// Store::Transact. It exists for changes whose parts depend on each other's results — a telemetry
// window filed under a behaviour found or created from its parameters, a growth step whose growth
// row names the library version just stored and which labels the behaviour it tuned — and must
// still happen completely or not at all.
//
// Each operation behaves exactly like the Store call of the same name (same validation, same
// messages) but runs inside the caller's transaction. An object is only valid inside the body it was
// passed to.
#pragma once

#include <cstdint>
#include <optional>
#include <string_view>

#include "storage/store.h"

namespace comot {

class StoreTransaction {
 public:
  StoreTransaction(const StoreTransaction&) = delete;
  StoreTransaction& operator=(const StoreTransaction&) = delete;

  // The platform's oldest behaviour with exactly these 11 parameters, if any.
  Result<std::optional<BehaviourRecord>> FindBehaviourByParams(std::string_view platform, const SwarmParams& params);
  Result<BehaviourRecord> AddBehaviour(BehaviourRecord behaviour);
  Result<BehaviourRecord> LabelBehaviour(std::int64_t id, std::string_view label);
  Result<WindowAck> InsertWindow(const TelemetryWindow& window);
  Result<int> AddLibraryVersionAndActivate(LibraryVersionRecord version);
  Result<GrowthRecord> AppendGrowth(GrowthRecord entry);
  Result<JobRecord> UpdateJob(std::string_view id, const JobUpdate& update);

 private:
  friend class Store;
  explicit StoreTransaction(Store& store) : store_(store) {}

  Store& store_;
};

}  // namespace comot
