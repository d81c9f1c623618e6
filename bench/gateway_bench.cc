// comot-gateway's figures (issue 13), the runtime in-process against an in-process comotd on
// loopback over a temporary SQLite file:
//  - streaming: windows per second one gateway sends and has acknowledged, from its spool through
//    the GatewayService stream into the store — windows of the 8-robot Pioneer swarm (ten ticks,
//    recorded in Bullet), produced as fast as the spool takes them; target ≥ 10 k windows/s. Beside
//    it, as a machine-independent ratio, the same windows over TelemetryService.Upload, one stream;
//  - reconnect: comotd shut down and started again on the same address and database; the time from
//    its start until the gateway is registered again, target ≤ 2 s (backoff capped at 1 s);
//  - memory while the server is down: the producer keeps appending while nobody acknowledges; the
//    spool stops it at --max-spooled windows, so the process's RSS grows by at most that many windows
//    however long the outage lasts.
// Client and server share the machine's cores, so every figure is a lower bound.
//   gateway_bench [--windows 20000] [--max-spooled 4096] [--reconnects 5] [--memory-spool]
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <grpcpp/grpcpp.h>

#include "bench/process_memory.h"
#include "comot/v1/library.grpc.pb.h"
#include "comot/v1/telemetry.grpc.pb.h"
#include "contract/types_conversion.h"
#include "data/bundled_data.h"
#include "engine/platform/presets.h"
#include "robot_gateways/gateway/gateway_runtime.h"
#include "robot_gateways/pioneer_sim/pioneer_swarm.h"
#include "server/comotd.h"
#include "server/loopback_port.h"

namespace {

using namespace comot;
using Clock = std::chrono::steady_clock;

constexpr const char* kToken = "gateway-bench-token";

double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The id under which the server stores Pioneer preset PR1.
std::int64_t Pr1BehaviourId(const contract::ClientChannel& channel) {
  auto library = v1::LibraryService::NewStub(channel.channel());
  grpc::ClientContext context;
  channel.Authorize(context);
  v1::ListBehavioursRequest request;
  request.set_platform("pioneer3dx");
  request.set_page_size(1000);
  v1::ListBehavioursResponse response;
  if (library->ListBehaviours(&context, request, &response).ok()) {
    for (const v1::Behaviour& b : response.behaviours()) {
      if (b.name() == "PR1") return b.id();
    }
  }
  std::fprintf(stderr, "the server holds no Pioneer PR1\n");
  std::exit(1);
}

// Ten control ticks of the Pioneer swarm running PR1, filed under its behaviour as a run's are.
v1::TelemetryWindow RecordedWindow(PioneerSwarm& swarm, const std::string& gateway_id, std::int64_t behaviour_id) {
  const std::vector<Preset> presets = *ParsePresets(embedded::PresetsJson());
  const Preset* pr1 = FindPreset(presets, "pioneer3dx", "PR1");
  swarm.Reset(1);
  v1::TelemetryWindow window;
  window.set_gateway_id(gateway_id);
  window.set_platform(swarm.description().name);
  window.set_behaviour_id(behaviour_id);
  for (const TrajectoryFrame& frame : swarm.Run(pr1->params, 10).frames) contract::ToProto(frame, window.add_frames());
  return window;
}

// Appends `count` copies of `templ` with the next sequences; false when the spool gave up.
bool Produce(gateway::WindowSpool& spool, v1::TelemetryWindow templ, std::uint64_t count,
             const std::function<bool()>& give_up) {
  for (std::uint64_t i = 0; i < count; ++i) {
    templ.set_sequence(spool.last_sequence() + 1);
    if (!spool.Append(templ, give_up).ok()) return false;
  }
  return true;
}

void WaitUntil(const std::function<bool()>& done, double seconds) {
  for (const auto start = Clock::now(); !done() && SecondsSince(start) < seconds;) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

std::unique_ptr<server::Comotd> StartServer(const server::ServerOptions& options) {
  Result<std::unique_ptr<server::Comotd>> server = server::Comotd::Start(options);
  if (!server.ok()) {
    std::fprintf(stderr, "cannot start comotd: %s\n", server.status().message().c_str());
    std::exit(1);
  }
  return std::move(*server);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"comot-gateway benchmarks: streaming rate, reconnect time, memory while the server is down"};
  std::uint64_t windows = 20000;
  std::size_t max_spooled = 4096;
  int reconnects = 5;
  bool memory_spool = false;
  app.add_option("--windows", windows, "windows streamed in the streaming run")->capture_default_str();
  app.add_option("--max-spooled", max_spooled, "the gateway's spool bound")->capture_default_str();
  app.add_option("--reconnects", reconnects, "server restarts timed")->capture_default_str();
  app.add_flag("--memory-spool", memory_spool, "spool in memory only (default: a spool file, as comot-gateway --spool)");
  CLI11_PARSE(app, argc, argv);

  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("comot_gateway_bench_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "token") << kToken << "\n";
  std::filesystem::permissions(dir / "token", std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  server::ServerOptions options;
  options.grpc_listen = "127.0.0.1:" + std::to_string(testing::FreeLoopbackPort());
  options.http_listen = "127.0.0.1:0";
  options.db_path = (dir / "comot.db").string();
  options.token_file = (dir / "token").string();
  std::unique_ptr<server::Comotd> comotd = StartServer(options);

  Result<contract::ClientChannel> channel =
      contract::ClientChannel::Open({.address = options.grpc_listen, .token = kToken, .token_file = "", .tls_ca_file = ""});
  if (!channel.ok()) return 1;
  PioneerSwarm swarm;
  const v1::TelemetryWindow window = RecordedWindow(swarm, "bench-gateway", Pr1BehaviourId(*channel));
  Result<std::unique_ptr<gateway::WindowSpool>> spool = gateway::WindowSpool::Open({.path = memory_spool ? "" : (dir / "gateway.spool").string(), .max_windows = max_spooled});
  if (!spool.ok()) return 1;
  gateway::GatewayOptions gateway_options;
  gateway_options.gateway_id = "bench-gateway";
  gateway::GatewayRuntime runtime(swarm, *channel, **spool, gateway_options);
  gateway::GatewaySummary summary;
  std::thread serving([&] { runtime.Serve(&summary); });
  WaitUntil([&] { return runtime.Progress().connections > 0; }, 10);

  // Streaming.
  {
    const auto start = Clock::now();
    std::thread producer([&] { Produce(**spool, window, windows, {}); });
    producer.join();
    WaitUntil([&] { return (*spool)->size() == 0; }, 600);
    const double seconds = SecondsSince(start);
    const gateway::GatewaySummary done = runtime.Progress();
    if (done.acks_accepted != windows) {
      std::fprintf(stderr, "only %llu of the windows were accepted\n", static_cast<unsigned long long>(done.acks_accepted));
      return 1;
    }
    const double gateway_rate = static_cast<double>(windows) / seconds;

    // The same windows over TelemetryService.Upload, one stream, for the ratio.
    auto stub = v1::TelemetryService::NewStub(channel->channel());
    grpc::ClientContext context;
    channel->Authorize(context);
    v1::UploadSummary uploaded;
    const auto upload_start = Clock::now();
    auto writer = stub->Upload(&context, &uploaded);
    v1::TelemetryWindow w = window;
    w.set_gateway_id("bench-upload");
    for (std::uint64_t i = 1; i <= windows; ++i) {
      w.set_sequence(i);
      if (!writer->Write(w)) break;
    }
    writer->WritesDone();
    const grpc::Status finished = writer->Finish();
    const double upload_rate = static_cast<double>(uploaded.accepted()) / SecondsSince(upload_start);
    std::printf("streaming: %.0f windows/s acknowledged (%llu windows of 8 robots x 10 frames, %zu bytes each, in %.2f s; "
                "target >= 10000; spool %s) = %.2f x TelemetryService.Upload's %.0f windows/s on one stream%s\n",
                gateway_rate, static_cast<unsigned long long>(windows), window.ByteSizeLong(), seconds,
                memory_spool ? "in memory" : "file",
                gateway_rate / upload_rate, upload_rate, finished.ok() ? "" : (" (upload failed: " + finished.error_message() + ")").c_str());
    std::fflush(stdout);
  }

  // Reconnect after a server restart on the same address and database.
  std::vector<double> reconnect_seconds;
  for (int r = 0; r < reconnects; ++r) {
    const int before = runtime.Progress().connections;
    comotd->Shutdown(std::chrono::seconds(5));
    comotd.reset();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the gateway backs off meanwhile
    comotd = StartServer(options);
    const auto started = Clock::now();
    WaitUntil([&] { return runtime.Progress().connections > before; }, 30);
    reconnect_seconds.push_back(SecondsSince(started));
  }
  std::sort(reconnect_seconds.begin(), reconnect_seconds.end());
  std::printf("reconnect after a server restart: median %.2f s, worst %.2f s over %d restarts (target <= 2 s; backoff "
              "100 ms doubling to 1 s, jittered)\n",
              reconnect_seconds[reconnect_seconds.size() / 2], reconnect_seconds.back(), reconnects);
  std::fflush(stdout);

  // Memory while the server is down: the producer runs into the spool's bound and waits there.
  comotd->Shutdown(std::chrono::seconds(5));
  comotd.reset();
  const double rss_before = bench::RssMiB();
  const auto give_up_at = Clock::now() + std::chrono::seconds(3);
  const std::uint64_t first = (*spool)->last_sequence();
  Produce(**spool, window, 10 * max_spooled, [&] { return Clock::now() >= give_up_at; });
  const double rss_after = bench::RssMiB();
  std::printf("server down: the producer appended %llu windows, then waited at the spool's bound until it gave up "
              "after 3 s; %zu windows (%.1f MiB) held; RSS %.1f -> %.1f MiB: bounded by --max-spooled x window size "
              "however long the outage\n",
              static_cast<unsigned long long>((*spool)->last_sequence() - first), (*spool)->size(),
              static_cast<double>((*spool)->bytes()) / (1024.0 * 1024.0), rss_before, rss_after);
  runtime.Stop();
  serving.join();
  std::filesystem::remove_all(dir);
  return 0;
}
