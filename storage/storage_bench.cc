// Telemetry ingestion into a real SQLite file (WAL, synchronous=FULL): robot-frames per second for
// single-window calls and for batches, with windows of 8 robots × 100 frames (10 s of a Pioneer
// swarm at 10 Hz). DESIGN §5's ingest target (≥ 100 k robot-frames/s) is for the whole gRPC path; this
// is the storage share of it.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>

#include "storage/frames_codec.h"
#include "storage/store.h"

namespace comot {
namespace {

constexpr int kRobots = 8;
constexpr int kFrames = 100;

std::vector<std::uint8_t> WindowBlob() {
  std::vector<SwarmFrame> frames(kFrames);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    frames[f].Resize(kRobots);
    for (std::size_t r = 0; r < kRobots; ++r) {
      frames[f].x[r] = 0.01 * static_cast<double>(f + r);
      frames[f].y[r] = 0.02 * static_cast<double>(f);
      frames[f].vx[r] = 0.5;
      frames[f].vy[r] = -0.5;
    }
  }
  return *EncodeFrames(frames);
}

class IngestFixture {
 public:
  IngestFixture()
      : dir_(std::filesystem::temp_directory_path() / ("comot_storage_bench_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(dir_);
    Result<std::unique_ptr<Store>> opened = Store::Open(dir_ / "comot.db");
    if (!opened.ok()) {
      std::fprintf(stderr, "storage_bench: %s\n", opened.status().message().c_str());
      std::exit(1);
    }
    store_ = std::move(*opened);
    (void)store_->CreatePlatform({"pioneer3dx", "{}", "[]", 0});
    window_.platform = "pioneer3dx";
    window_.gateway_id = "bench";
    window_.robots = kRobots;
    window_.frames = kFrames;
    window_.tick_seconds = 0.1;
    window_.frames_blob = WindowBlob();
  }
  ~IngestFixture() {
    store_.reset();
    std::filesystem::remove_all(dir_);
  }

  TelemetryWindow NextWindow() {
    window_.sequence = next_sequence_++;
    return window_;
  }
  Store& store() { return *store_; }

 private:
  std::filesystem::path dir_;
  std::unique_ptr<Store> store_;
  TelemetryWindow window_;
  std::int64_t next_sequence_ = 0;
};

void BM_InsertWindowsBatched(benchmark::State& state) {
  IngestFixture fixture;
  const auto batch_size = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    std::vector<TelemetryWindow> batch;
    for (std::size_t i = 0; i < batch_size; ++i) batch.push_back(fixture.NextWindow());
    if (!fixture.store().InsertWindows(batch).ok()) state.SkipWithError("insert failed");
  }
  state.counters["robot_frames_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * static_cast<double>(batch_size) * kRobots * kFrames,
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_InsertWindowsBatched)->Arg(1)->Arg(16)->Arg(64)->UseRealTime();

void BM_RetriedWindowIsAcknowledged(benchmark::State& state) {
  IngestFixture fixture;
  const TelemetryWindow window = fixture.NextWindow();
  (void)fixture.store().InsertWindow(window);
  for (auto _ : state) {
    Result<WindowAck> ack = fixture.store().InsertWindow(window);
    if (!ack.ok() || ack->newly_stored) state.SkipWithError("retry was not a duplicate");
  }
}
BENCHMARK(BM_RetriedWindowIsAcknowledged)->UseRealTime();

}  // namespace
}  // namespace comot

BENCHMARK_MAIN();
