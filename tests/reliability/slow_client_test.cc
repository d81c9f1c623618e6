// Slow and silent clients against a real comotd process, while a well-behaved client — an anonymous
// reader calling GetPlatform over gRPC and a health check polling /healthz, each every 100 ms — keeps
// being served without waiting for any of them:
//   - slow-loris over HTTP: idle connections, request heads and bodies sent a byte a second, bodies
//     with and without the token. Without the token a body is refused before it is read; everything
//     else is cut off at --http-request-timeout.
//   - silent gRPC streams: anonymous TuneLive sessions fill --max-anonymous-streams and the next is
//     refused, while callers with the token still get places; silent ones, anonymous or not, end at
//     --stream-idle-timeout and give their places back.
// Both timeouts are 2 s here, so "not waiting for them" is a bound of half that on the good client.
#include <gtest/gtest.h>

#include <regex>
#include <thread>

#include "comot/v1/telemetry.grpc.pb.h"
#include "comot/v1/tuning.grpc.pb.h"
#include "server/test_http_client.h"
#include "tests/reliability/harness/comot_api.h"
#include "tests/reliability/harness/comotd_child.h"
#include "tests/reliability/harness/healthz.h"
#include "tests/reliability/harness/latency_probe.h"
#include "tests/reliability/harness/scratch_directory.h"
#include "tests/reliability/harness/slow_http_connections.h"
#include "tests/reliability/harness/sphero_windows.h"

namespace comot::reliability {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

constexpr auto kTimeout = 2s;  // --stream-idle-timeout and --http-request-timeout
constexpr int kAnonymousStreams = 4;
constexpr double kGoodClientBoundMs = 1000.0;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

class SlowClientTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const ComotdLaunch launch{
        .binary = COMOTD_BINARY,
        .output_dir = dir_.path(),
        .db = dir_.db_path(),
        .token_file = dir_.token_file(),
        .extra_flags = {"--allow-anonymous-reads", "--max-anonymous-streams", std::to_string(kAnonymousStreams),
                        "--stream-idle-timeout", "2", "--http-request-timeout", "2"}};
    Result<std::unique_ptr<ComotdChild>> started = ComotdChild::Start(launch);
    ASSERT_TRUE(started.ok()) << started.status().message();
    comotd_ = std::move(*started);
    anonymous_ = std::make_unique<ComotApi>(comotd_->grpc_address(), "");
    api_ = std::make_unique<ComotApi>(comotd_->grpc_address(), dir_.token());
    good_grpc_ = std::make_unique<LatencyProbe>([this] { return anonymous_->GetPlatform(kSphero).status(); }, 100ms);
    good_http_ = std::make_unique<LatencyProbe>([port = comotd_->http_port()] { return GetHealthz(port); }, 100ms);
  }

  // The well-behaved client got every answer, none later than half a timeout.
  void ExpectTheGoodClientServedThroughout() {
    for (LatencyProbe* probe : {good_grpc_.get(), good_http_.get()}) {
      const Latencies latencies = probe->Take();
      EXPECT_EQ(latencies.failures, 0u) << latencies.first_failure;
      EXPECT_GT(latencies.ms.size(), 10u);
      EXPECT_LT(latencies.max(), kGoodClientBoundMs) << "p50 " << latencies.p50() << " ms";
    }
  }

  // comot_grpc_streams_open{caller} from /metrics; -1 when absent.
  double OpenStreams(const std::string& caller) {
    server::testing::TestHttpRequest request;
    request.target = "/metrics";
    const Result<server::testing::TestHttpResponse> metrics = server::testing::HttpCall(comotd_->http_port(), request);
    if (!metrics.ok()) return -1;
    std::smatch value;
    const std::regex series("\ncomot_grpc_streams_open\\{caller=\"" + caller + "\"\\} ([0-9.e+]+)");
    return std::regex_search(metrics->body, value, series) ? std::stod(value[1]) : -1;
  }
  bool WaitForOpenStreams(const std::string& caller, double count) {
    for (const auto deadline = Clock::now() + 5s; Clock::now() < deadline; std::this_thread::sleep_for(10ms)) {
      if (OpenStreams(caller) == count) return true;
    }
    return false;
  }

  ScratchDirectory dir_{"slow_client_test", "slow-client-test-token"};
  std::unique_ptr<ComotdChild> comotd_;
  std::unique_ptr<ComotApi> anonymous_;
  std::unique_ptr<ComotApi> api_;
  std::unique_ptr<LatencyProbe> good_grpc_;
  std::unique_ptr<LatencyProbe> good_http_;
};

TEST_F(SlowClientTest, SlowLorisOverHttpIsCutOffAndTheGoodClientNeverWaitsForIt) {
  const std::string body_head = "Host: 127.0.0.1\r\nContent-Type: application/json\r\nContent-Length: 100000\r\n";
  enum Kind { kIdle, kHead, kBodyWithoutToken, kBodyWithToken };  // the order of `kinds`
  const std::vector<SlowConnectionKind> kinds = {
      IdleConnection(),
      TricklingHead(),
      {"slow body without the token",
       "POST /v1/platforms/spherobolt/libraries:rebuild HTTP/1.1\r\n" + body_head + "\r\n{", std::string(4096, ' ')},
      {"slow body with the token",
       "POST /v1/platforms/spherobolt:tune HTTP/1.1\r\n" + body_head + "Authorization: Bearer " + dir_.token() +
           "\r\n\r\n{",
       std::string(4096, ' ')},
  };
  constexpr auto kTricklePeriod = 1s;
  SlowHttpConnections slow(comotd_->http_port(), 200, kinds, kTricklePeriod);
  std::this_thread::sleep_for(2 * kTimeout);
  EXPECT_EQ(slow.open(), 0) << "connections outlived the request timeout";
  const std::vector<SlowConnectionResult> results = slow.Stop();

  for (const SlowConnectionResult& connection : results) {
    const std::string& kind = kinds[connection.kind].name;
    ASSERT_TRUE(connection.connected) << kind;
    if (!connection.closed_after) {
      ADD_FAILURE() << kind << " still open after " << Seconds(2 * kTimeout) << " s, having received '"
                    << connection.status_line << "'";
      continue;
    }
    // civetweb looks at the time a request has taken whenever a byte arrives: at most a trickle period late.
    EXPECT_LT(*connection.closed_after, Seconds(kTimeout + kTricklePeriod) + 0.5) << kind;
    if (connection.kind == kBodyWithoutToken) {
      EXPECT_EQ(connection.status_line.substr(0, 12), "HTTP/1.1 401") << kind << ": " << connection.status_line;
      EXPECT_LT(*connection.closed_after, 1.0) << kind << ": refused before its body";
    } else if (connection.kind == kBodyWithToken) {
      EXPECT_EQ(connection.status_line.substr(0, 12), "HTTP/1.1 408") << kind << ": " << connection.status_line;
      EXPECT_GE(*connection.closed_after, Seconds(kTimeout) - 0.1) << kind;
    }
  }
  ExpectTheGoodClientServedThroughout();
}

TEST_F(SlowClientTest, SilentStreamsEndAtTheIdleTimeoutAndAnonymousOnesCannotCrowdOutTheToken) {
  const auto tuning = v1::TuningService::NewStub(OwnChannel(comotd_->grpc_address()));
  const auto telemetry = v1::TelemetryService::NewStub(OwnChannel(comotd_->grpc_address()));
  struct Silent {
    std::unique_ptr<grpc::ClientContext> context;
    std::unique_ptr<grpc::ClientReaderWriter<v1::TuneLiveClientMessage, v1::TuneLiveServerMessage>> stream;
    Clock::time_point opened = Clock::now();
  };
  const auto open_silent_session = [&] {
    Silent session;
    session.context = CallContext("", 30s);
    session.stream = tuning->TuneLive(session.context.get());
    return session;
  };
  std::vector<Silent> anonymous;
  for (int i = 0; i < kAnonymousStreams; ++i) anonymous.push_back(open_silent_session());
  ASSERT_TRUE(WaitForOpenStreams("anonymous", kAnonymousStreams));
  Silent refused = open_silent_session();
  v1::TuneLiveServerMessage message;
  EXPECT_FALSE(refused.stream->Read(&message));
  const grpc::Status refusal = refused.stream->Finish();
  EXPECT_EQ(refusal.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED) << refusal.error_message();
  EXPECT_NE(refusal.error_message().find("--max-anonymous-streams"), std::string::npos) << refusal.error_message();

  // Uploads with the token that send one window and fall silent; a sender with the token still gets
  // through beside them and the anonymous sessions.
  const Result<std::vector<v1::Behaviour>> behaviours = api_->Behaviours(kSphero);
  ASSERT_TRUE(behaviours.ok()) << behaviours.status().message();
  const WindowTemplates windows({behaviours->front()});
  struct SilentUpload {
    std::unique_ptr<grpc::ClientContext> context;
    v1::UploadSummary summary;
    std::unique_ptr<grpc::ClientWriter<v1::TelemetryWindow>> writer;
    Clock::time_point silent_since;
  };
  std::vector<SilentUpload> uploads(20);
  for (size_t i = 0; i < uploads.size(); ++i) {
    uploads[i].context = CallContext(dir_.token(), 30s);
    uploads[i].writer = telemetry->Upload(uploads[i].context.get(), &uploads[i].summary);
    ASSERT_TRUE(uploads[i].writer->Write(windows.Window("silent-" + std::to_string(i), 1)));
    uploads[i].silent_since = Clock::now();
  }
  const Result<v1::UploadSummary> beside = api_->Upload({windows.Window("well-behaved", 1)});
  ASSERT_TRUE(beside.ok()) << beside.status().message();
  EXPECT_EQ(beside->accepted(), 1u);

  const auto expect_idle_end = [](const grpc::Status& status, Clock::time_point silent_since, const char* what) {
    EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << what << ": " << status.error_message();
    EXPECT_NE(status.error_message().find("--stream-idle-timeout"), std::string::npos) << status.error_message();
    const double after = Seconds(Clock::now() - silent_since);
    EXPECT_GE(after, Seconds(kTimeout) - 0.1) << what;
    EXPECT_LT(after, Seconds(kTimeout) + 1.5) << what;
  };
  for (Silent& session : anonymous) expect_idle_end(session.stream->Finish(), session.opened, "anonymous TuneLive");
  for (size_t i = 0; i < uploads.size(); ++i) {
    expect_idle_end(uploads[i].writer->Finish(), uploads[i].silent_since, "silent Upload");
    const Result<std::uint64_t> last = api_->LastSequence("silent-" + std::to_string(i));
    ASSERT_TRUE(last.ok()) << last.status().message();
    EXPECT_EQ(*last, 1u) << "the window sent before the silence is stored";
  }
  // Their places are free again.
  EXPECT_TRUE(WaitForOpenStreams("anonymous", 0));
  Silent again = open_silent_session();
  EXPECT_TRUE(WaitForOpenStreams("anonymous", 1));
  again.context->TryCancel();
  again.stream->Finish();
  ExpectTheGoodClientServedThroughout();
}

}  // namespace
}  // namespace comot::reliability
