#include "tests/reliability/harness/load_scenario.h"

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <memory>
#include <numeric>
#include <thread>

#include "engine/common/rng.h"
#include "tests/reliability/harness/comot_api.h"
#include "tests/reliability/harness/comotd_child.h"
#include "tests/reliability/harness/healthz.h"

namespace comot::reliability {
namespace {

using namespace std::chrono_literals;

// A socket per slow connection and per stream on both sides of loopback: more than the usual 1024.
int RaiseOpenFileLimit() {
  rlimit limit{};
  ::getrlimit(RLIMIT_NOFILE, &limit);
  limit.rlim_cur = limit.rlim_max;
  ::setrlimit(RLIMIT_NOFILE, &limit);
  ::getrlimit(RLIMIT_NOFILE, &limit);
  return static_cast<int>(limit.rlim_cur);
}

// Tune starts from a random behaviour, as a lab tuning its robots would.
Result<v1::SwarmParams> TuningStart(const std::vector<v1::Behaviour>& presets) {
  for (const v1::Behaviour& b : presets) {
    if (b.name() == "SR1") return b.params();
  }
  return Status::NotFound("no preset SR1 of spherobolt to tune from");
}

Status BuildPresetLibrary(ComotApi& api, const std::vector<v1::Behaviour>& presets) {
  Result<v1::UploadSummary> uploaded = api.Upload(OneWindowEach(presets, "load-library", kLibraryWindowTicks));
  if (!uploaded.ok()) return uploaded.status();
  if (uploaded->accepted() != presets.size()) {
    return Status::Internal("the presets' windows were not all stored: " + uploaded->DebugString());
  }
  return api.Rebuild(kSphero).status();
}

// Every stream on a thread and a connection of its own, as many gateways would be; Connect streams
// take the even places. Their first windows spread over one period, so they do not arrive in step.
std::vector<StreamOutcome> RunStreams(const LoadOptions& options, const std::string& address, const std::string& token,
                                      const WindowTemplates& windows, const v1::PlatformDescription& platform,
                                      Rng& rng) {
  std::vector<StreamOutcome> outcomes(static_cast<size_t>(options.streams));
  std::vector<std::thread> threads;
  for (int i = 0; i < options.streams; ++i) {
    StreamPace pace;
    pace.windows_per_second = options.windows_per_second;
    pace.duration = options.stream_seconds;
    pace.first_after = std::chrono::milliseconds(static_cast<int>(rng.Uniform(0, 1000.0 / options.windows_per_second)));
    threads.emplace_back([&, i, pace] {
      const StreamEndpoint endpoint{OwnChannel(address), token, &windows};
      char id[32];
      if (i % 2 == 0) {
        std::snprintf(id, sizeof id, "load-gateway-%04d", i / 2);
        v1::Register registration;
        registration.set_gateway_id(id);
        registration.set_platform(platform.name());
        registration.set_robots(platform.agent_count());
        registration.set_arena_width(platform.arena_width());
        registration.set_arena_height(platform.arena_height());
        registration.set_software("comot load scenario");
        outcomes[i] = RunConnectStream(endpoint, registration, pace);
      } else {
        std::snprintf(id, sizeof id, "load-uploader-%04d", i / 2);
        outcomes[i] = RunUploadStream(endpoint, id, 1, pace);
      }
    });
  }
  for (std::thread& thread : threads) thread.join();
  return outcomes;
}

}  // namespace

std::uint64_t StreamPhase::refused() const {
  return std::count_if(streams.begin(), streams.end(), [](const StreamOutcome& s) { return !s.status.ok(); });
}
std::uint64_t StreamPhase::sent() const {
  return std::accumulate(streams.begin(), streams.end(), std::uint64_t{0},
                         [](std::uint64_t n, const StreamOutcome& s) { return n + s.sent; });
}
std::uint64_t StreamPhase::acknowledged() const {
  return std::accumulate(streams.begin(), streams.end(), std::uint64_t{0},
                         [](std::uint64_t n, const StreamOutcome& s) { return n + s.acknowledged.size(); });
}
std::uint64_t StreamPhase::rejected() const {
  return std::accumulate(streams.begin(), streams.end(), std::uint64_t{0},
                         [](std::uint64_t n, const StreamOutcome& s) { return n + s.rejected; });
}
std::string StreamPhase::first_refusal() const {
  for (const StreamOutcome& s : streams) {
    if (!s.status.ok()) {
      return FromGrpc(s.gateway_id, s.status).message() + " after " + std::to_string(s.seconds) + " s, " +
             std::to_string(s.sent) + " windows sent";
    }
  }
  return "";
}

int SlowPhase::connected() const {
  return static_cast<int>(
      std::count_if(connections.begin(), connections.end(), [](const SlowConnectionResult& c) { return c.connected; }));
}
std::vector<double> SlowPhase::close_times() const {
  std::vector<double> times;
  for (const SlowConnectionResult& c : connections) {
    if (c.closed_after) times.push_back(*c.closed_after);
  }
  std::sort(times.begin(), times.end());
  return times;
}

Result<LoadResults> RunLoad(const LoadOptions& options, const ScratchDirectory& dir) {
  LoadResults results;
  results.open_file_limit = RaiseOpenFileLimit();  // before comotd starts: it inherits the limit
  const ComotdLaunch launch{.binary = options.comotd_binary,
                            .output_dir = dir.path(),
                            .db = dir.db_path(),
                            .token_file = dir.token_file(),
                            .extra_flags = options.comotd_flags};
  Result<std::unique_ptr<ComotdChild>> comotd = ComotdChild::Start(launch);
  if (!comotd.ok()) return comotd.status();
  const std::string address = (*comotd)->grpc_address();
  const int http_port = (*comotd)->http_port();
  ProcessSampler sampler((*comotd)->pid(), 250ms);
  results.server_at_start = sampler.TakePeaks();

  ComotApi api(address, dir.token());
  Result<std::vector<v1::Behaviour>> behaviours = api.Behaviours(kSphero);
  if (!behaviours.ok()) return behaviours.status();
  const std::vector<v1::Behaviour> presets = Presets(*behaviours);
  Result<v1::SwarmParams> tuning_start = TuningStart(presets);
  if (!tuning_start.ok()) return tuning_start.status();
  if (Status built = BuildPresetLibrary(api, presets); !built.ok()) return built;
  Result<v1::Platform> platform = api.GetPlatform(kSphero);
  if (!platform.ok()) return platform.status();
  const WindowTemplates windows(presets);
  Rng rng(options.seed);

  {
    // Each call with a seed of its own; budget and tuner the defaults.
    v1::TuneRequest tune;
    tune.set_platform(std::string(kSphero));
    *tune.mutable_current_params() = *tuning_start;
    Rng tune_seeds = Rng::Derive(options.seed, 1);
    ComotApi tuner(address, dir.token());
    LatencyProbe tune_probe(
        [&] {
          tune.set_seed(tune_seeds.Next());
          return tuner.Tune(tune).status();
        },
        0ms);
    LatencyProbe healthz_probe([http_port] { return GetHealthz(http_port); }, options.healthz_period);
    sampler.TakePeaks();
    const auto start = std::chrono::steady_clock::now();
    results.streams.streams = RunStreams(options, address, dir.token(), windows, platform->description(), rng);
    results.streams.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    results.streams.tune = tune_probe.Take();
    results.streams.healthz = healthz_probe.Take();
    results.streams.server = sampler.TakePeaks();
  }
  results.streams.connect_streams = (options.streams + 1) / 2;
  results.streams.upload_streams = options.streams / 2;
  Result<StoredOnce> stored = CheckStoredOnce(api, kSphero, platform->window_count(), results.streams.streams);
  if (!stored.ok()) return stored.status();
  results.streams.stored = *stored;

  {
    LatencyProbe healthz_probe([http_port] { return GetHealthz(http_port); }, options.healthz_period);
    sampler.TakePeaks();
    SlowHttpConnections slow(http_port, options.slow_connections, {IdleConnection(), TricklingHead()}, 1s);
    std::this_thread::sleep_for(options.slow_seconds);
    results.slow.healthz = healthz_probe.Take();
    results.slow.connections = slow.Stop();
    results.slow.server = sampler.TakePeaks();
  }
  results.server_at_end = ReadProcessStatus((*comotd)->pid()).value_or(ProcessStatus{});
  results.exit_code = (*comotd)->Stop(30s).value_or(-1);
  return results;
}

}  // namespace comot::reliability
