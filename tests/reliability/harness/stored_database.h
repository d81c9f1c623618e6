// What a comotd's database file holds, read on a connection of its own (storage/database.h) —
// beside a running comotd, which WAL lets a reader do, or after it stopped — for what no API call
// shows: whether the file is intact, and each sender's stored sequences one by one.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "engine/common/status.h"
#include "storage/database.h"

namespace comot::reliability {

class StoredDatabase {
 public:
  // NOT_FOUND when there is no such file (opening would create an empty one).
  static Result<StoredDatabase> Open(const std::filesystem::path& db);

  // "ok" when SQLite finds the file intact; otherwise its complaints.
  Result<std::string> IntegrityCheck();
  // Every sender's stored sequences, ascending; a sequence stored twice appears twice.
  Result<std::map<std::string, std::vector<std::int64_t>>> Sequences();
  // Platforms whose window_count (what GetPlatform reports, kept by triggers) is not the number of
  // their stored windows, as "spherobolt: 12 counted, 13 stored".
  Result<std::vector<std::string>> MiscountedPlatforms();

 private:
  explicit StoredDatabase(Database database) : database_(std::move(database)) {}
  Database database_;
};

// Every sender's stored sequences (StoredDatabase::Sequences) of the file at `db` once it is found
// intact and every platform's window counter right; otherwise what is wrong (a failed check is
// INTERNAL naming it). What the crash and load tests both require of a database comotd left.
Result<std::map<std::string, std::vector<std::int64_t>>> IntactSequences(const std::filesystem::path& db);

// Empty when a sender's `stored` sequences are 1 … N, each once, and hold every `acknowledged` one
// (windows go to the store in the order they were sent, so a gap is a window lost); otherwise what
// is wrong, naming the sender.
std::string CheckSender(const std::string& sender, const std::vector<std::int64_t>& stored,
                        const std::vector<std::uint64_t>& acknowledged);

}  // namespace comot::reliability
