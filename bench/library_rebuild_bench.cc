// RebuildLibrary and the growth job's store reads against a store that holds a lot of telemetry
// (issue 16: 4.9–6.4 s at 64 k windows; target ≤ 100 ms at 1 M), through the server's own code:
// ServiceCore's LibraryManager::RebuildLibrary, LoadStoredRobotData for random behaviours (what a
// growth job reads before its first iteration), Store::CountWindows, and Store::ListWindows of one
// behaviour (what both do once per behaviour).
//
// The store is a Sphero lab's (3 robots; windows of ten control ticks with timestamps, as gateways
// send them: 560 bytes): the seeded presets and a growth history's behaviours, labelled, each with
// a 30 s run (12 windows) — the data a library is built from — and unlabelled 5-minute recordings
// (120 windows each) for the rest, which no library reads. Frames are real simulated Sphero runs;
// recordings reuse the runs' windows.
//
// Filling a 1 M-window file takes a while, so each composition is filled once into a cache
// ($TMPDIR/comot_bench_cache, the file name says composition and schema version) and every run works
// on a copy: a rebuild stores a version, and the cache stays as it was filled.
//   library_rebuild_bench [--benchmark_filter=…]
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <unistd.h>
#include <utility>
#include <vector>

#include "engine/common/rng.h"
#include "engine/platform/param_sampling.h"
#include "robot_gateways/sphero/sphero_swarm.h"
#include "server/core/service_core.h"
#include "server/core/stored_frames.h"
#include "server/core/stored_robot_data.h"
#include "storage/schema.h"
#include "storage/store_transaction.h"

namespace comot {
namespace {

constexpr std::string_view kPlatform = "spherobolt";
constexpr std::string_view kGateway = "bench-lab";
constexpr int kWindowFrames = 10;
constexpr int kRunWindows = 12;
constexpr int kRecordingWindows = 120;
constexpr int kWindowsPerTransaction = 8192;  // few commits: synchronous=FULL syncs each one

struct Composition {
  std::int64_t windows = 0;
  int labelled_behaviours = 0;  // the presets included

  bool operator<(const Composition& o) const {
    return std::pair(windows, labelled_behaviours) < std::pair(o.windows, o.labelled_behaviours);
  }
};

[[noreturn]] void Fail(const std::string& what, const Status& status) {
  std::fprintf(stderr, "library_rebuild_bench: %s: %s\n", what.c_str(), status.message().c_str());
  std::exit(1);
}

template <typename T>
T Must(Result<T> result, const std::string& what) {
  if (!result.ok()) Fail(what, result.status());
  return std::move(*result);
}

const ServerArtefacts& Artefacts() {
  static const ServerArtefacts artefacts = Must(ServerArtefacts::Load(std::nullopt), "artefacts");
  return artefacts;
}

// The encoded windows of a 30 s simulated run.
std::vector<std::vector<std::uint8_t>> RunWindows(const SwarmParams& params, std::uint64_t seed) {
  SpheroSwarm swarm;
  swarm.Reset(seed);
  const Trajectory run = swarm.Run(params, kRunWindows * kWindowFrames);
  const std::span<const TrajectoryFrame> frames(run.frames);
  std::vector<std::vector<std::uint8_t>> windows;
  for (size_t first = 0; first + kWindowFrames <= frames.size(); first += kWindowFrames) {
    windows.push_back(Must(EncodeTrajectoryFrames(frames.subspan(first, kWindowFrames)), "encoding a window"));
  }
  return windows;
}

// A behaviour to store with its windows; id 0 until it is stored (the seeded presets already are).
struct PlannedBehaviour {
  BehaviourRecord record;
  std::vector<std::vector<std::uint8_t>> run;  // labelled: its own run; empty: recording from the pool
  std::int64_t windows = 0;
};

// Labelled behaviours spread evenly among the recordings, as a lab's history interleaves them.
std::vector<PlannedBehaviour> Plan(Store& store, Composition c) {
  const PlatformDescription sphero = SpheroSwarm().description();
  Rng draws(7);
  std::vector<PlannedBehaviour> labelled;
  for (const BehaviourRecord& preset : Must(store.ListBehaviours(kPlatform), "presets")) {
    if (preset.label != "unlabelled") labelled.push_back({preset, {}, kRunWindows});
  }
  for (int k = static_cast<int>(labelled.size()); k < c.labelled_behaviours; ++k) {
    const bool sampled = k % 2 == 0;
    const std::string label = sampled || k % 4 == 1 ? "random" : "collective";
    labelled.push_back({{0, std::string(kPlatform), "growth-" + std::to_string(k), sampled ? "sampled" : "tuned",
                         label, SampleUniform(sphero, draws), 0},
                        {},
                        kRunWindows});
  }
  for (size_t k = 0; k < labelled.size(); ++k) labelled[k].run = RunWindows(labelled[k].record.params, k + 1);

  std::int64_t unlabelled = c.windows - static_cast<std::int64_t>(labelled.size()) * kRunWindows;
  const std::int64_t recordings = (unlabelled + kRecordingWindows - 1) / kRecordingWindows;
  std::vector<PlannedBehaviour> plan;
  size_t next_labelled = 0;
  for (std::int64_t r = 0; r < recordings; ++r) {
    while (next_labelled < labelled.size() &&
           static_cast<std::int64_t>(next_labelled) * recordings <= r * static_cast<std::int64_t>(labelled.size())) {
      plan.push_back(std::move(labelled[next_labelled++]));
    }
    const std::int64_t windows = std::min<std::int64_t>(kRecordingWindows, unlabelled);
    unlabelled -= windows;
    plan.push_back({{0, std::string(kPlatform), "recording-" + std::to_string(r), "telemetry", "unlabelled",
                     SampleUniform(sphero, draws), 0},
                    {},
                    windows});
  }
  while (next_labelled < labelled.size()) plan.push_back(std::move(labelled[next_labelled++]));
  return plan;
}

// Stores the plan through the store's own writes, a few large transactions at a time.
void Fill(Store& store, Composition c) {
  std::vector<PlannedBehaviour> plan = Plan(store, c);
  std::vector<std::vector<std::uint8_t>> pool;
  for (const PlannedBehaviour& b : plan) pool.insert(pool.end(), b.run.begin(), b.run.end());
  std::int64_t sequence = 0;
  for (size_t next = 0; next < plan.size();) {
    const Status filled = store.Transact([&](StoreTransaction& t) -> Status {
      for (std::int64_t in_transaction = 0; next < plan.size() && in_transaction < kWindowsPerTransaction; ++next) {
        PlannedBehaviour& b = plan[next];
        if (b.record.id == 0) {
          Result<BehaviourRecord> added = t.AddBehaviour(b.record);
          if (!added.ok()) return added.status();
          b.record = *added;
        }
        for (std::int64_t w = 0; w < b.windows; ++w, ++in_transaction) {
          TelemetryWindow window;
          window.platform = std::string(kPlatform);
          window.behaviour_id = b.record.id;
          window.gateway_id = std::string(kGateway);
          window.sequence = ++sequence;
          window.robots = 3;
          window.frames = kWindowFrames;
          window.tick_seconds = 0.25;
          window.frames_blob = b.run.empty() ? pool[static_cast<size_t>(sequence) % pool.size()] : b.run[w];
          if (Result<WindowAck> ack = t.InsertWindow(window); !ack.ok()) return ack.status();
        }
      }
      return Status::Ok();
    });
    if (!filled.ok()) Fail("filling", filled);
  }
}

void RemoveDatabase(const std::filesystem::path& path) {
  for (const char* suffix : {"", "-wal", "-shm"}) std::filesystem::remove(path.string() + suffix);
}

std::filesystem::path CachedStore(Composition c) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "comot_bench_cache";
  const std::filesystem::path path =
      dir / ("library-rebuild-schema" + std::to_string(SchemaMigrations().size()) + "-" + std::to_string(c.windows) +
             "-windows-" + std::to_string(c.labelled_behaviours) + "-labelled.db");
  if (std::filesystem::exists(path)) return path;
  // Filled under another name and renamed once complete, so an interrupted fill is never reused.
  const std::filesystem::path partial = path.string() + ".partial";
  std::filesystem::create_directories(dir);
  RemoveDatabase(partial);
  const auto started = std::chrono::steady_clock::now();
  {
    std::unique_ptr<Store> store = Must(Store::Open(partial), "opening " + partial.string());
    std::unique_ptr<ServiceCore> core = Must(ServiceCore::Start(*store, Artefacts()), "starting the core");
    Fill(*store, c);
  }
  std::filesystem::rename(partial, path);
  std::fprintf(stderr, "library_rebuild_bench: filled %s in %.1f s\n", path.c_str(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count());
  return path;
}

// A working copy of a cached store, opened with a service core on it.
class BenchServer {
 public:
  explicit BenchServer(Composition c)
      : path_(std::filesystem::temp_directory_path() /
              ("comot_library_rebuild_bench_" + std::to_string(::getpid()) + "_" + std::to_string(c.windows) + "_" +
               std::to_string(c.labelled_behaviours) + ".db")) {
    std::filesystem::copy_file(CachedStore(c), path_, std::filesystem::copy_options::overwrite_existing);
    store_ = Must(Store::Open(path_), "opening " + path_.string());
    core_ = Must(ServiceCore::Start(*store_, Artefacts()), "starting the core");
    const std::int64_t stored = Must(store_->GetPlatform(kPlatform), "platform").window_count;
    if (stored != c.windows) {
      Fail("the cached store", Status::Internal(std::to_string(stored) + " windows instead of " +
                                                std::to_string(c.windows) + "; remove the cache"));
    }
    for (const BehaviourRecord& b : Must(store_->ListBehaviours(kPlatform), "behaviours")) {
      if (b.label == "random" && b.window_count > 0) a_random_behaviour_ = b.id;
    }
  }
  ~BenchServer() {
    core_.reset();
    store_.reset();
    RemoveDatabase(path_);
  }

  Store& store() { return *store_; }
  ServiceCore& core() { return *core_; }
  std::int64_t a_random_behaviour() const { return a_random_behaviour_; }

 private:
  std::filesystem::path path_;
  std::unique_ptr<Store> store_;
  std::unique_ptr<ServiceCore> core_;
  std::int64_t a_random_behaviour_ = 0;
};

BenchServer& ServerFor(const benchmark::State& state) {
  static std::map<Composition, std::unique_ptr<BenchServer>> servers;
  const Composition c{state.range(0), static_cast<int>(state.range(1))};
  std::unique_ptr<BenchServer>& server = servers[c];
  if (!server) server = std::make_unique<BenchServer>(c);
  return *server;
}

void BM_RebuildLibrary(benchmark::State& state) {
  BenchServer& server = ServerFor(state);
  std::int64_t library_windows = 0;
  for (auto _ : state) {
    Result<LibraryVersionInfo> built = server.core().libraries().RebuildLibrary(kPlatform, {}, /*activate=*/false);
    if (!built.ok()) Fail("RebuildLibrary", built.status());
    library_windows = built->record.window_count;
  }
  state.counters["library_windows"] = static_cast<double>(library_windows);
}

void BM_GrowthStartRead(benchmark::State& state) {
  BenchServer& server = ServerFor(state);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        Must(LoadStoredRobotData(server.store(), kPlatform, BehaviourSelection::kRandomOnly), "growth read"));
  }
}

void BM_CountPlatformWindows(benchmark::State& state) {
  BenchServer& server = ServerFor(state);
  for (auto _ : state) benchmark::DoNotOptimize(Must(server.store().CountWindows(kPlatform), "count"));
}

void BM_ListOneBehavioursWindows(benchmark::State& state) {
  BenchServer& server = ServerFor(state);
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        Must(server.store().ListWindows(kPlatform, server.a_random_behaviour()), "one behaviour's windows"));
  }
}

// {stored windows, labelled behaviours}: the 64 k and the 1 M target with a growth history of
// 200 labelled behaviours, and 1 M with ten times the labelled data, to show what a rebuild costs
// per window it reads.
void Compositions(benchmark::internal::Benchmark* b) {
  b->ArgNames({"windows", "labelled"});
  b->Args({65'536, 200})->Args({1'048'576, 200})->Args({1'048'576, 2'000});
  b->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_RebuildLibrary)->Apply(Compositions);
BENCHMARK(BM_GrowthStartRead)->Apply(Compositions);
BENCHMARK(BM_CountPlatformWindows)->Apply(Compositions);
BENCHMARK(BM_ListOneBehavioursWindows)->Apply(Compositions);

}  // namespace
}  // namespace comot

BENCHMARK_MAIN();
