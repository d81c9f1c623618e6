#include "tests/reliability/harness/stored_once.h"

#include <algorithm>
#include <map>

namespace comot::reliability {
namespace {

constexpr size_t kProblemsShown = 5;

}  // namespace

Result<StoredOnce> CheckStoredOnce(ComotApi& api, std::string_view platform, std::uint64_t windows_before,
                                   const std::vector<StreamOutcome>& streams) {
  StoredOnce check;
  std::map<std::string, std::vector<std::uint64_t>> acknowledged;  // by sender
  for (const StreamOutcome& stream : streams) {
    std::vector<std::uint64_t>& mine = acknowledged[stream.gateway_id];
    mine.insert(mine.end(), stream.acknowledged.begin(), stream.acknowledged.end());
  }
  const auto problem = [&](std::string text) {
    if (check.problems.size() < kProblemsShown) check.problems.push_back(std::move(text));
  };
  for (auto& [sender, sequences] : acknowledged) {
    Result<std::uint64_t> last = api.LastSequence(sender);
    if (!last.ok()) return last.status();
    check.sender_sequences += static_cast<std::int64_t>(*last);
    std::sort(sequences.begin(), sequences.end());
    if (std::adjacent_find(sequences.begin(), sequences.end()) != sequences.end()) {
      problem(sender + ": a sequence acknowledged twice");
    }
    check.acknowledged += sequences.size();
    const auto above = std::upper_bound(sequences.begin(), sequences.end(), *last);
    if (above != sequences.end()) {
      check.lost += static_cast<std::uint64_t>(sequences.end() - above);
      problem(sender + ": acknowledged up to " + std::to_string(sequences.back()) + ", the server holds up to " +
              std::to_string(*last));
    }
    check.stored_unacknowledged += *last - static_cast<std::uint64_t>(above - sequences.begin());
  }
  Result<v1::Platform> after = api.GetPlatform(platform);
  if (!after.ok()) return after.status();
  check.stored = static_cast<std::int64_t>(after->window_count()) - static_cast<std::int64_t>(windows_before);
  return check;
}

}  // namespace comot::reliability
