// Store::Transact and the operations it offers; each forwards to the *Locked helper the Store's own
// call of the same name uses, so the two cannot drift apart.
#include "storage/store_transaction.h"

#include <utility>

#include "storage/transaction.h"

namespace comot {

Status Store::Transact(const std::function<Status(StoreTransaction&)>& body) {
  std::lock_guard lock(mutex_);
  StoreTransaction transaction(*this);
  return InTransaction(database_, [&] { return body(transaction); });
}

Result<std::optional<BehaviourRecord>> StoreTransaction::FindBehaviourByParams(std::string_view platform,
                                                                               const SwarmParams& params) {
  return store_.FindBehaviourByParamsLocked(platform, params);
}

Result<BehaviourRecord> StoreTransaction::AddBehaviour(BehaviourRecord behaviour) {
  return store_.InsertBehaviourLocked(std::move(behaviour));
}

Result<BehaviourRecord> StoreTransaction::LabelBehaviour(std::int64_t id, std::string_view label) {
  return store_.LabelBehaviourLocked(id, label);
}

Result<WindowAck> StoreTransaction::InsertWindow(const TelemetryWindow& window) {
  return store_.StoreWindowLocked(window);
}

Result<int> StoreTransaction::AddLibraryVersionAndActivate(LibraryVersionRecord version) {
  return store_.InsertAndActivateLibraryVersionLocked(std::move(version));
}

Result<GrowthRecord> StoreTransaction::AppendGrowth(GrowthRecord entry) {
  return store_.AppendGrowthLocked(std::move(entry));
}

Result<JobRecord> StoreTransaction::UpdateJob(std::string_view id, const JobUpdate& update) {
  return store_.UpdateJobLocked(id, update);
}

}  // namespace comot
