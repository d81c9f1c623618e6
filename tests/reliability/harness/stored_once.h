// Holds comotd's store to what its streams were told, through the API alone (as the load bench, which
// may run against a server it does not own, must): every acknowledged window stored exactly once.
//
// The senders are new to the server and write sequences 1, 2, … in order, and the server stores a
// sender's windows in arrival order, so what it holds of a sender is 1 … GetSender's last sequence.
// Then an acknowledged sequence above that is lost, and a platform that gained more or fewer windows
// than the senders' last sequences add up to holds one twice or misses one below a last sequence.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "engine/common/status.h"
#include "tests/reliability/harness/comot_api.h"
#include "tests/reliability/harness/telemetry_streams.h"

namespace comot::reliability {

struct StoredOnce {
  std::uint64_t acknowledged = 0;
  // GetPlatform's window_count after the streams less before them.
  std::int64_t stored = 0;
  // Σ over the senders of GetSender's last sequence.
  std::int64_t sender_sequences = 0;
  // Acknowledged windows above their sender's last stored sequence.
  std::uint64_t lost = 0;
  // Stored windows no acknowledgement reported: a stream cut off before its acks (not an error).
  std::uint64_t stored_unacknowledged = 0;
  // The first few senders that broke the rules, and how.
  std::vector<std::string> problems;

  // stored − sender_sequences: > 0 a window stored twice, < 0 one missing below a last sequence.
  std::int64_t doubled_or_missing() const { return stored - sender_sequences; }
  bool ok() const { return lost == 0 && doubled_or_missing() == 0 && problems.empty(); }
};

Result<StoredOnce> CheckStoredOnce(ComotApi& api, std::string_view platform, std::uint64_t windows_before,
                                   const std::vector<StreamOutcome>& streams);

}  // namespace comot::reliability
