// The load bench's scenario (bench/load_bench, tests/reliability/harness/load_scenario.h) at a size
// ctest can afford — 40 streams for 10 s, 100 slow HTTP connections for 5 s — asserting only what
// must hold at any size and on any machine: no stream refused, every acknowledged window stored
// exactly once (through the API, and then sequence by sequence in the database), every Tune and
// /healthz call answered, comotd stopping cleanly. Latencies are printed, not judged: ctest runs
// other tests beside it. The sizes are the bench's (make reliability).
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "tests/reliability/harness/load_report.h"
#include "tests/reliability/harness/load_scenario.h"
#include "tests/reliability/harness/stored_database.h"

namespace comot::reliability {
namespace {

using namespace std::chrono_literals;

TEST(LoadTest, ManyStreamsAndSlowConnectionsLoseNothingAndLockNobodyOut) {
  LoadOptions options;
  options.comotd_binary = COMOTD_BINARY;
  options.streams = 40;
  options.stream_seconds = 10s;
  options.slow_connections = 100;
  options.slow_seconds = 5s;
  ScratchDirectory dir("load_test", "load-test-token");
  const Result<LoadResults> results = RunLoad(options, dir);
  ASSERT_TRUE(results.ok()) << results.status().message();
  PrintLoadReport(options, *results, stdout);

  const StreamPhase& streams = results->streams;
  EXPECT_EQ(streams.refused(), 0u) << streams.first_refusal();
  EXPECT_EQ(streams.rejected(), 0u);
  EXPECT_GT(streams.acknowledged(), 0u);
  EXPECT_EQ(streams.acknowledged(), streams.sent()) << "every stream ended as planned, so every window has its ack";
  EXPECT_TRUE(streams.stored.ok());
  EXPECT_EQ(streams.tune.failures, 0u) << streams.tune.first_failure;
  EXPECT_GT(streams.tune.ms.size(), 0u);
  for (const Latencies* healthz : {&streams.healthz, &results->slow.healthz}) {
    EXPECT_EQ(healthz->failures, 0u) << healthz->first_failure;
    EXPECT_GT(healthz->ms.size(), 0u);
  }
  EXPECT_EQ(results->slow.connected(), options.slow_connections);
  EXPECT_EQ(results->exit_code, 0);

  Result<std::map<std::string, std::vector<std::int64_t>>> stored = IntactSequences(dir.db_path());
  ASSERT_TRUE(stored.ok()) << stored.status().message();
  for (const StreamOutcome& stream : streams.streams) {
    EXPECT_EQ(CheckSender(stream.gateway_id, (*stored)[stream.gateway_id], stream.acknowledged), "");
    EXPECT_EQ((*stored)[stream.gateway_id].size(), stream.sent) << stream.gateway_id;
  }
}

}  // namespace
}  // namespace comot::reliability
