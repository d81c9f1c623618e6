// comotd's figures (issue 6 targets), against an in-process server on loopback ports over a
// temporary SQLite file, driven by real gRPC and HTTP clients in the same process:
//  - telemetry ingest over gRPC Upload streams: robot-frames per second, target ≥ 100 k, with the
//    windows a gateway sends (ten control ticks of the 8-robot Pioneer swarm), and as a multiple of
//    SQLite's raw insert rate for the same windows on the same machine;
//  - memory: the process's RSS (/proc/self/status) before and after that sustained ingest run — flat
//    means no growth with the data ingested (the figure is over 5 minutes: --ingest-seconds 300);
//  - Tune latency with 8 concurrent clients, p50 / p99, target p99 ≤ 100 ms;
//  - HTTP GET /v1/platforms, requests per second over keep-alive connections, on a fresh database
//    and again after the ingest run has stored its windows.
// Client and server share the machine's cores, so every figure is a lower bound for the server.
//   server_bench [--ingest-seconds 30] [--ingest-streams 2] [--window-frames 10]
//                [--tune-clients 8] [--tune-calls 50] [--http-clients 4] [--http-seconds 5] [--sqlite-seconds 5]
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <grpcpp/grpcpp.h>

#include "bench/process_memory.h"
#include "engine/common/quantile.h"
#include "comot/v1/library.grpc.pb.h"
#include "comot/v1/telemetry.grpc.pb.h"
#include "comot/v1/tuning.grpc.pb.h"
#include "robot_gateways/sphero/sphero_swarm.h"
#include "server/comotd.h"
#include "server/types_conversion.h"
#include "storage/database.h"
#include "storage/frames_codec.h"
#include "storage/transaction.h"

namespace {

using namespace comot;
using namespace comot::server;
using Clock = std::chrono::steady_clock;

constexpr const char* kToken = "server-bench-token";
constexpr int kWindowsPerStream = 200;  // then the stream closes and the next one opens, as gateways reconnect

double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::unique_ptr<grpc::ClientContext> Context() {
  auto context = std::make_unique<grpc::ClientContext>();
  context->AddMetadata("authorization", std::string("Bearer ") + kToken);
  return context;
}

void Check(const grpc::Status& status, const char* what) {
  if (!status.ok()) {
    std::fprintf(stderr, "%s: %s\n", what, status.error_message().c_str());
    std::exit(1);
  }
}

v1::Behaviour FindBehaviour(v1::LibraryService::Stub& library, const std::string& platform, const std::string& name) {
  v1::ListBehavioursRequest request;
  request.set_platform(platform);
  v1::ListBehavioursResponse response;
  Check(library.ListBehaviours(Context().get(), request, &response), "ListBehaviours");
  for (const v1::Behaviour& b : response.behaviours()) {
    if (b.name() == name) return b;
  }
  std::fprintf(stderr, "no behaviour %s\n", name.c_str());
  std::exit(1);
}

// A window of the Pioneer swarm (8 robots) under behaviour PR1: plausible poses and velocities.
v1::TelemetryWindow PioneerWindow(std::int64_t behaviour_id, int frames) {
  v1::TelemetryWindow window;
  window.set_platform("pioneer3dx");
  window.set_behaviour_id(behaviour_id);
  for (int f = 0; f < frames; ++f) {
    v1::Frame* frame = window.add_frames();
    frame->set_seconds(0.1 * f);
    for (int r = 0; r < 8; ++r) {
      v1::RobotState* robot = frame->add_robots();
      robot->set_x(2.0 + r + 0.05 * f);
      robot->set_y(10.0 - 0.5 * r + 0.02 * f);
      robot->set_vx(0.5);
      robot->set_vy(0.2);
      robot->set_heading(0.38);
    }
  }
  return window;
}

struct IngestResult {
  double seconds = 0.0;
  double windows = 0.0;
  double robot_frames = 0.0;
};

// `streams` clients, each sending windows over successive Upload streams until `seconds` have passed.
IngestResult Ingest(const std::shared_ptr<grpc::Channel>& channel, const v1::TelemetryWindow& templ, int streams,
                    double seconds, const std::string& run) {
  std::atomic<std::uint64_t> accepted{0};
  const auto start = Clock::now();
  std::vector<std::thread> clients;
  for (int c = 0; c < streams; ++c) {
    clients.emplace_back([&, c] {
      auto stub = v1::TelemetryService::NewStub(channel);
      v1::TelemetryWindow window = templ;
      window.set_gateway_id("bench-" + run + "-" + std::to_string(c));
      std::uint64_t sequence = 0;
      while (SecondsSince(start) < seconds) {
        v1::UploadSummary summary;
        auto context = Context();
        auto writer = stub->Upload(context.get(), &summary);
        for (int w = 0; w < kWindowsPerStream; ++w) {
          window.set_sequence(++sequence);
          if (!writer->Write(window)) break;
        }
        writer->WritesDone();
        Check(writer->Finish(), "Upload");
        accepted += summary.accepted();
      }
    });
  }
  for (std::thread& client : clients) client.join();
  IngestResult result;
  result.seconds = SecondsSince(start);
  result.windows = static_cast<double>(accepted.load());
  result.robot_frames = result.windows * templ.frames_size() * 8;
  return result;
}

// SQLite's own insert rate on this machine, in robot-frames per second: `blob_bytes` blobs (one
// stored window each) into a bare table of a fresh file at `path`, under the store's pragmas (WAL,
// synchronous = FULL: every commit waits for the disk), `per_transaction` windows per transaction,
// for `seconds`. Each insert prepares its statement as the store does.
double RawSqliteRobotFrames(const std::filesystem::path& path, size_t blob_bytes, int robot_frames_per_window,
                            int per_transaction, double seconds) {
  Result<Database> db = Database::Open(path);
  Status status = db.ok() ? db->Exec("PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL; "
                                     "CREATE TABLE windows (id INTEGER PRIMARY KEY, gateway TEXT, seq INTEGER, "
                                     "frames BLOB)")
                          : db.status();
  const std::vector<std::uint8_t> blob(blob_bytes, 0x5a);
  std::int64_t seq = 0;
  const auto start = Clock::now();
  while (status.ok() && SecondsSince(start) < seconds) {
    status = InTransaction(*db, [&]() -> Status {
      for (int w = 0; w < per_transaction; ++w) {
        Result<Statement> insert = db->Prepare("INSERT INTO windows (gateway, seq, frames) VALUES (?, ?, ?)");
        if (!insert.ok()) return insert.status();
        insert->BindAll(std::string_view("bench"), ++seq, blob);
        COMOT_RETURN_IF_ERROR(insert->Run());
      }
      return Status::Ok();
    });
  }
  if (!status.ok()) {
    std::fprintf(stderr, "SQLite reference: %s\n", status.message().c_str());
    std::exit(1);
  }
  return static_cast<double>(seq) * robot_frames_per_window / SecondsSince(start);
}

// Stored windows of every Sphero preset and an active library built from them, so Tune can run.
void PrepareSpheroLibrary(v1::LibraryService::Stub& library, v1::TelemetryService::Stub& telemetry) {
  v1::ListBehavioursRequest request;
  request.set_platform("spherobolt");
  v1::ListBehavioursResponse behaviours;
  Check(library.ListBehaviours(Context().get(), request, &behaviours), "ListBehaviours");
  std::uint64_t sequence = 0;
  for (const v1::Behaviour& b : behaviours.behaviours()) {
    SpheroSwarm swarm;
    swarm.Reset(++sequence);
    v1::TelemetryWindow window;
    window.set_gateway_id("bench-sphero");
    window.set_sequence(sequence);
    window.set_platform("spherobolt");
    window.set_behaviour_id(b.id());
    for (const TrajectoryFrame& frame : swarm.Run(*ParamsFromProto(b.params(), "params"), 40).frames) {
      ToProto(frame, window.add_frames());
    }
    v1::WindowAck ack;
    Check(telemetry.UploadWindow(Context().get(), window, &ack), "UploadWindow");
  }
  v1::RebuildLibraryRequest rebuild;
  rebuild.set_platform("spherobolt");
  rebuild.set_activate(true);
  v1::LibraryVersion version;
  Check(library.RebuildLibrary(Context().get(), rebuild, &version), "RebuildLibrary");
}

std::vector<double> TuneLatencies(const std::shared_ptr<grpc::Channel>& channel, const v1::SwarmParams& start,
                                  int clients, int calls) {
  std::vector<double> latencies;
  std::mutex mutex;
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&, c] {
      auto stub = v1::TuningService::NewStub(channel);
      v1::TuneRequest request;
      request.set_platform("spherobolt");
      *request.mutable_current_params() = start;
      std::vector<double> mine;
      for (int i = 0; i < calls; ++i) {
        request.set_seed(static_cast<std::uint64_t>(c * calls + i + 1));
        v1::TuneResponse response;
        const auto t0 = Clock::now();
        Check(stub->Tune(Context().get(), request, &response), "Tune");
        mine.push_back(SecondsSince(t0) * 1e3);
      }
      std::lock_guard lock(mutex);
      latencies.insert(latencies.end(), mine.begin(), mine.end());
    });
  }
  for (std::thread& thread : threads) thread.join();
  return latencies;
}

// One keep-alive HTTP/1.1 connection sending GET `target` until `seconds` have passed; answers counted.
std::uint64_t HttpGetLoop(int port, const std::string& target, double seconds) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) return 0;
  const std::string request = "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer " + kToken +
                              "\r\n\r\n";
  std::uint64_t answered = 0;
  std::string buffer;
  char chunk[65536];
  for (const auto start = Clock::now(); SecondsSince(start) < seconds; ++answered) {
    if (::send(fd, request.data(), request.size(), 0) != static_cast<ssize_t>(request.size())) break;
    size_t header_end = std::string::npos, length = 0;
    while (header_end == std::string::npos || buffer.size() < header_end + 4 + length) {
      const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
      if (n <= 0) {
        ::close(fd);
        return answered;
      }
      buffer.append(chunk, static_cast<size_t>(n));
      if (header_end == std::string::npos && (header_end = buffer.find("\r\n\r\n")) != std::string::npos) {
        const size_t at = buffer.find("Content-Length: ");
        length = at < header_end ? std::stoul(buffer.substr(at + 16)) : 0;
      }
    }
    buffer.erase(0, header_end + 4 + length);
  }
  ::close(fd);
  return answered;
}

// GET /v1/platforms from `clients` keep-alive connections for `seconds`: answers per second.
double HttpRate(int port, int clients, double seconds) {
  std::atomic<std::uint64_t> answered{0};
  std::vector<std::thread> threads;
  const auto start = Clock::now();
  for (int c = 0; c < clients; ++c) {
    threads.emplace_back([&] { answered += HttpGetLoop(port, "/v1/platforms", seconds); });
  }
  for (std::thread& thread : threads) thread.join();
  return static_cast<double>(answered.load()) / SecondsSince(start);
}

}  // namespace

int main(int argc, char** argv) {
  double ingest_seconds = 30.0, http_seconds = 5.0, sqlite_seconds = 5.0;
  int ingest_streams = 2, window_frames = 10, tune_clients = 8, tune_calls = 50, http_clients = 4;
  CLI::App app{"comotd benchmarks: telemetry ingest, memory, Tune latency, HTTP throughput"};
  app.add_option("--ingest-seconds", ingest_seconds, "length of the sustained ingest run")->capture_default_str();
  app.add_option("--ingest-streams", ingest_streams, "concurrent Upload clients")->capture_default_str();
  app.add_option("--window-frames", window_frames, "frames per telemetry window")->capture_default_str();
  app.add_option("--tune-clients", tune_clients, "concurrent Tune clients")->capture_default_str();
  app.add_option("--tune-calls", tune_calls, "Tune calls per client")->capture_default_str();
  app.add_option("--http-clients", http_clients, "concurrent keep-alive HTTP clients")->capture_default_str();
  app.add_option("--http-seconds", http_seconds, "length of the HTTP run")->capture_default_str();
  app.add_option("--sqlite-seconds", sqlite_seconds, "length of each raw SQLite insert run")->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("comot_server_bench_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "token") << kToken << "\n";
  std::filesystem::permissions(dir / "token", std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  ServerOptions options;
  options.grpc_listen = "127.0.0.1:0";
  options.http_listen = "127.0.0.1:0";
  options.db_path = (dir / "comot.db").string();
  options.token_file = (dir / "token").string();
  Result<std::unique_ptr<Comotd>> server = Comotd::Start(options);
  if (!server.ok()) {
    std::fprintf(stderr, "cannot start comotd: %s\n", server.status().message().c_str());
    return 1;
  }
  const std::shared_ptr<grpc::Channel> channel =
      grpc::CreateChannel((*server)->grpc_address(), grpc::InsecureChannelCredentials());
  auto library = v1::LibraryService::NewStub(channel);
  auto telemetry = v1::TelemetryService::NewStub(channel);

  std::printf("HTTP GET /v1/platforms, %d keep-alive clients, fresh database: %.0f requests/s\n", http_clients,
              HttpRate((*server)->http_port(), http_clients, http_seconds));
  std::fflush(stdout);

  const v1::TelemetryWindow templ = PioneerWindow(FindBehaviour(*library, "pioneer3dx", "PR1").id(), window_frames);
  Ingest(channel, templ, ingest_streams, 2.0, "warmup");
  const double rss_before = bench::RssMiB();
  const IngestResult ingest = Ingest(channel, templ, ingest_streams, ingest_seconds, "sustained");
  const double rss_after = bench::RssMiB();
  // Absolute rates differ 2–3x between machines of the same kind, mostly in how fast the disk syncs
  // and the core runs SQLite. SQLite inserting the same windows on the same file system with the same
  // pragmas is bound by the same two, so the ingest over it is largely machine-independent. Upload
  // commits a stream's windows in batches (up to 64 windows or 65 536 robot-frames, see
  // server/telemetry_api.cc), so the reference runs one window per transaction and that batch size.
  const int robot_frames_per_window = window_frames * 8;
  const size_t blob_bytes =  // stored windows carry the gateway's per-frame seconds
      static_cast<size_t>(window_frames) * (8 * kBytesPerRobotFrame + kBytesPerFrameSeconds);
  const int batch = std::min(64, ((1 << 16) + robot_frames_per_window - 1) / robot_frames_per_window);
  const double sqlite_single =
      RawSqliteRobotFrames(dir / "sqlite_single.db", blob_bytes, robot_frames_per_window, 1, sqlite_seconds);
  const double sqlite_batched =
      RawSqliteRobotFrames(dir / "sqlite_batched.db", blob_bytes, robot_frames_per_window, batch, sqlite_seconds);
  const double ingest_rate = ingest.robot_frames / ingest.seconds;
  std::printf("telemetry ingest (gRPC Upload, %d streams, %d-frame windows of 8 robots): %.0f robot-frames/s "
              "(%.0f windows/s over %.1f s; target >= 100000) = %.2f x SQLite's raw insert rate batched as "
              "Upload batches\n",
              ingest_streams, window_frames, ingest_rate, ingest.windows / ingest.seconds, ingest.seconds,
              ingest_rate / sqlite_batched);
  std::printf("  SQLite raw insert of %zu-byte windows, bare table, WAL, synchronous=FULL, same file system: "
              "%.0f robot-frames/s one window per transaction (ingest = %.2f x), %.0f robot-frames/s %d per "
              "transaction as Upload batches them (ingest = %.2f x)\n",
              blob_bytes, sqlite_single, ingest_rate / sqlite_single, sqlite_batched, batch,
              ingest_rate / sqlite_batched);
  std::printf("memory (RSS of server and clients) around that run: %.1f MiB before, %.1f MiB after (%+.1f MiB for "
              "%.1f M robot-frames stored)\n",
              rss_before, rss_after, rss_after - rss_before, ingest.robot_frames / 1e6);
  std::fflush(stdout);

  PrepareSpheroLibrary(*library, *telemetry);
  const std::vector<double> tunes =
      TuneLatencies(channel, FindBehaviour(*library, "spherobolt", "SR1").params(), tune_clients, tune_calls);
  std::printf("Tune over gRPC, %d concurrent clients, %zu calls: p50 %.1f ms, p99 %.1f ms (target p99 <= 100 ms)\n",
              tune_clients, tunes.size(), Quantile(tunes, 0.5), Quantile(tunes, 0.99));
  std::fflush(stdout);

  std::printf("HTTP GET /v1/platforms, %d keep-alive clients, after the ingest run: %.0f requests/s\n", http_clients,
              HttpRate((*server)->http_port(), http_clients, http_seconds));

  (*server)->Shutdown(std::chrono::seconds(5));
  server->reset();
  std::filesystem::remove_all(dir);
  return 0;
}
