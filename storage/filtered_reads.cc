#include "storage/filtered_reads.h"

namespace comot {

// Both searched on telemetry_windows_by_platform (platform, behaviour_id). An index entry ends with
// the rowid, so one behaviour's entries are already in stored order and need no sort.
std::string SelectWindowsSql(std::string_view columns, WindowScope scope) {
  return "SELECT " + std::string(columns) + " FROM telemetry_windows WHERE platform = ?1" +
         (scope == WindowScope::kOneBehaviour ? " AND behaviour_id = ?2" : "") + " ORDER BY id";
}

std::string CountWindowsSql(WindowScope scope) {
  return std::string("SELECT COUNT(*) FROM telemetry_windows WHERE platform = ?1") +
         (scope == WindowScope::kOneBehaviour ? " AND behaviour_id = ?2" : "");
}

// One state is searched on jobs_by_state; every job is the whole table anyway.
std::string SelectJobsSql(std::string_view columns, JobScope scope) {
  return "SELECT " + std::string(columns) + " FROM jobs" + (scope == JobScope::kOneState ? " WHERE state = ?1" : "") +
         " ORDER BY created_at, rowid";
}

// Searched on behaviours_by_label (platform, label), one range per label; the window counter the
// telemetry triggers keep leaves out behaviours without windows before any window is read.
std::string SelectBehavioursWithWindowsSql(std::string_view columns, std::size_t label_count) {
  std::string labels = "?2";
  for (std::size_t k = 1; k < label_count; ++k) labels += ", ?" + std::to_string(k + 2);
  return "SELECT " + std::string(columns) + " FROM behaviours WHERE platform = ?1 AND label IN (" + labels +
         ") AND window_count > 0 ORDER BY id";
}

}  // namespace comot
