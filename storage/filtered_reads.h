// The SQL of the store's reads that select part of a table: a platform's telemetry windows or one
// behaviour's, every job or those in one state, the behaviours a library is built from.
//
// Each case is its own statement, never one with `(?2 IS NULL OR column = ?2)`: SQLite plans a
// statement once for every binding, so that form cannot search an index on the optional column, and
// reading one behaviour's windows walked the index entries of every window of the platform, once
// per behaviour of a rebuild: its cost grew with every window stored (issue 16). The plans
// each statement gets are asserted in filtered_reads_test.cc; the SQL lives here so those tests can
// ask SQLite for them.
//
// `columns` is the caller's select list, whose order its row reader knows; the plan depends only on
// the filter and the order.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace comot {

// Which windows: ?1 is the platform, and with kOneBehaviour ?2 the behaviour id.
enum class WindowScope { kPlatform, kOneBehaviour };

// Rows in the order they were stored.
std::string SelectWindowsSql(std::string_view columns, WindowScope scope);
std::string CountWindowsSql(WindowScope scope);

// Which jobs: with kOneState ?1 is the state.
enum class JobScope { kAll, kOneState };

// Oldest first.
std::string SelectJobsSql(std::string_view columns, JobScope scope);

// The platform's (?1) behaviours with telemetry whose label is one of `label_count` (≥ 1) parameters
// from ?2 on, by id.
std::string SelectBehavioursWithWindowsSql(std::string_view columns, std::size_t label_count);

}  // namespace comot
