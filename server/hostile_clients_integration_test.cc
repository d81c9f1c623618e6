// Slow, silent, numerous and malformed clients against a real comotd on loopback (issue 16): long-lived
// gRPC calls hold no thread, so many of them leave room for every other caller; anonymous callers
// have their own limit; a stream that keeps the server waiting, or lasts too long, ends with
// DEADLINE_EXCEEDED; bytes that are not a message end the call with INVALID_ARGUMENT; HTTP checks
// the token before it reads a body and bounds how long a request may take to arrive.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <regex>
#include <thread>

#include <gmock/gmock.h>
#include <grpcpp/generic/generic_stub.h>
#include <gtest/gtest.h>

#include "server/comotd_test_support.h"

namespace comot::server::testing {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

// The value of `metric{labels}` in the server's /metrics, or -1.
double MetricValue(const std::string& metrics, const std::string& series) {
  const size_t at = metrics.find("\n" + series + " ");
  return at == std::string::npos ? -1.0 : std::stod(metrics.substr(at + series.size() + 2));
}

// A TCP connection to the HTTP port that sends what the test says, when it says.
class RawConnection {
 public:
  explicit RawConnection(int port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(static_cast<uint16_t>(port));
    inet_pton(AF_INET, "127.0.0.1", &address.sin_addr);
    connected_ = ::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) == 0;
  }
  ~RawConnection() { ::close(fd_); }
  bool connected() const { return connected_; }
  bool Send(std::string_view bytes) { return ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) > 0; }
  // What the server sent until it closed the connection or `timeout` passed.
  std::string Receive(std::chrono::milliseconds timeout) {
    timeval tv{static_cast<time_t>(timeout.count() / 1000), static_cast<suseconds_t>(timeout.count() % 1000 * 1000)};
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
    std::string received;
    char buffer[4096];
    for (ssize_t n; (n = ::recv(fd_, buffer, sizeof(buffer), 0)) > 0;) received.append(buffer, static_cast<size_t>(n));
    return received;
  }

 private:
  int fd_;
  bool connected_ = false;
};

// One raw gRPC call (bytes in, bytes out) through the generic stub, step by step on a completion
// queue: what a client with a broken or hostile encoder sends.
class RawCall {
 public:
  RawCall(const std::shared_ptr<grpc::Channel>& channel, const std::string& method, std::string_view token = kToken)
      : stub_(channel), context_(Context(token)) {
    call_ = stub_.PrepareCall(context_.get(), method, &queue_);
    call_->StartCall(Tag(1));
    ok_ = Await(1);
  }
  ~RawCall() { queue_.Shutdown(); }

  bool Write(std::string_view bytes) {
    const grpc::Slice slice(bytes.data(), bytes.size());
    const grpc::ByteBuffer buffer(&slice, 1);
    call_->Write(buffer, Tag(2));
    return Await(2);
  }
  grpc::Status Finish() {
    call_->WritesDone(Tag(3));
    Await(3);
    grpc::Status status;
    call_->Finish(&status, Tag(4));
    Await(4);
    return status;
  }

 private:
  static void* Tag(std::intptr_t n) { return reinterpret_cast<void*>(n); }
  bool Await(std::intptr_t tag) {
    void* got = nullptr;
    bool ok = false;
    while (queue_.Next(&got, &ok)) {
      if (got == Tag(tag)) return ok;
    }
    return false;
  }

  grpc::GenericStub stub_;
  std::unique_ptr<grpc::ClientContext> context_;
  grpc::CompletionQueue queue_;
  std::unique_ptr<grpc::GenericClientAsyncReaderWriter> call_;
  bool ok_ = false;
};

std::string Serialized(const google::protobuf::Message& message) { return message.SerializeAsString(); }

// Not a protobuf message of any type: a length-delimited field 1 whose length runs past the end.
constexpr std::string_view kNotProtobuf = "\x0a\x7f\x01\x02";

class HostileClientsTest : public ComotdTest {
 protected:
  HostileClientsTest() {
    adjust_options_ = [](ServerOptions* options) {
      options->allow_anonymous_reads = true;
      options->streams.max_anonymous_streams = 2;
      options->streams.idle_timeout = 600ms;
      options->streams.max_duration = 3s;
      options->http_connections = 16;
      options->http_request_timeout = 1s;
    };
  }

  double OpenStreams(const std::string& caller) {
    return MetricValue(Http("GET", "/metrics", "", "").body, "comot_grpc_streams_open{caller=\"" + caller + "\"}");
  }
  bool WaitForOpenStreams(const std::string& caller, double count) {
    for (int i = 0; i < 500; ++i) {
      if (OpenStreams(caller) == count) return true;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }

  v1::TelemetryWindow PresetWindow(std::string gateway, std::uint64_t sequence) {
    return Window(Behaviour("SR1"), std::move(gateway), sequence, 10);
  }
};

// The synchronous server gave each stream a thread and refused every caller past 16 ("Server
// Threadpool Exhausted"); on the callback API 64 open uploads cost no thread, and a unary call and a
// new stream get through while they stay open.
TEST_F(HostileClientsTest, ManyOpenUploadsLeaveRoomForEveryOtherCaller) {
  constexpr int kStreams = 64;
  struct OpenUpload {
    std::unique_ptr<grpc::ClientContext> context = Context();
    v1::UploadSummary summary;
    std::unique_ptr<grpc::ClientWriter<v1::TelemetryWindow>> writer;
  };
  std::vector<OpenUpload> uploads(kStreams);
  for (int i = 0; i < kStreams; ++i) {
    uploads[i].writer = telemetry_->Upload(uploads[i].context.get(), &uploads[i].summary);
    ASSERT_TRUE(uploads[i].writer->Write(PresetWindow("uploader-" + std::to_string(i), 1))) << i;
  }
  ASSERT_TRUE(WaitForOpenStreams("token", kStreams));

  v1::GetPlatformRequest request;
  request.set_platform(std::string(kSphero));
  v1::Platform platform;
  const grpc::Status read = library_->GetPlatform(Context(kToken, 5s).get(), request, &platform);
  EXPECT_TRUE(read.ok()) << read.error_message();
  EXPECT_EQ(Upload({PresetWindow("latecomer", 1)}).acks(0).result(), v1::WindowAck::ACCEPTED);

  for (int i = 0; i < kStreams; ++i) {
    uploads[i].writer->WritesDone();
    const grpc::Status status = uploads[i].writer->Finish();
    ASSERT_TRUE(status.ok()) << i << ": " << status.error_message();
    ASSERT_EQ(uploads[i].summary.acks_size(), 1) << i;
    EXPECT_EQ(uploads[i].summary.acks(0).result(), v1::WindowAck::ACCEPTED) << i;
  }
  EXPECT_TRUE(WaitForOpenStreams("token", 0));
}

// Anonymous callers share their own small limit, so they can never take the places gateways need.
TEST_F(HostileClientsTest, AnonymousStreamsHaveALimitOfTheirOwn) {
  auto silent_session = [&](std::string_view token) {
    auto context = Context(token, 30s);
    auto stream = tuning_->TuneLive(context.get());
    return std::make_pair(std::move(context), std::move(stream));
  };
  auto first = silent_session("");
  auto second = silent_session("");
  ASSERT_TRUE(WaitForOpenStreams("anonymous", 2));
  auto third = silent_session("");
  v1::TuneLiveServerMessage message;
  EXPECT_FALSE(third.second->Read(&message));
  const grpc::Status refused = third.second->Finish();
  EXPECT_EQ(refused.error_code(), grpc::StatusCode::RESOURCE_EXHAUSTED);
  EXPECT_THAT(refused.error_message(), HasSubstr("--max-anonymous-streams"));

  // A caller with the token is counted apart.
  auto with_token = silent_session(kToken);
  EXPECT_TRUE(WaitForOpenStreams("token", 1));
  first.first->TryCancel();
  first.second->Finish();
  ASSERT_TRUE(WaitForOpenStreams("anonymous", 1));
  auto fourth = silent_session("");
  EXPECT_TRUE(WaitForOpenStreams("anonymous", 2));
}

// A silent stream ends once it has kept the server waiting for the idle timeout — before its
// start, its register, its next window or the observation a proposal asked for.
TEST_F(HostileClientsTest, StreamsThatKeepTheServerWaitingEndAtTheIdleTimeout) {
  auto expect_idle_end = [](const grpc::Status& status, const char* what) {
    EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << what << ": " << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr("--stream-idle-timeout")) << what;
  };
  {
    auto context = Context();
    v1::UploadSummary summary;
    auto writer = telemetry_->Upload(context.get(), &summary);
    ASSERT_TRUE(writer->Write(PresetWindow("idler", 1)));
    std::this_thread::sleep_for(1500ms);
    expect_idle_end(writer->Finish(), "Upload");
  }
  {
    auto context = Context();
    auto stream = tuning_->TuneLive(context.get());
    v1::TuneLiveServerMessage message;
    EXPECT_FALSE(stream->Read(&message));
    expect_idle_end(stream->Finish(), "TuneLive without start");
  }
  {
    auto context = Context();
    auto stream = gateway_->Connect(context.get());
    v1::ServerMessage message;
    EXPECT_FALSE(stream->Read(&message));
    expect_idle_end(stream->Finish(), "Connect without register");
  }
  // What the idle upload sent before it fell silent was stored.
  v1::GetSenderRequest sender;
  sender.set_gateway_id("idler");
  v1::Sender answer;
  ASSERT_TRUE(telemetry_->GetSender(Context().get(), sender, &answer).ok());
  EXPECT_EQ(answer.last_sequence(), 1u);
}

TEST_F(HostileClientsTest, AnUploadEndsAtTheLongestDurationAllowed) {
  auto context = Context();
  v1::UploadSummary summary;
  auto writer = telemetry_->Upload(context.get(), &summary);
  const auto start = std::chrono::steady_clock::now();
  std::uint64_t sequence = 0;
  while (std::chrono::steady_clock::now() - start < 6s && writer->Write(PresetWindow("long", ++sequence))) {
    std::this_thread::sleep_for(200ms);
  }
  const grpc::Status status = writer->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::DEADLINE_EXCEEDED) << status.error_message();
  EXPECT_THAT(status.error_message(), HasSubstr("--stream-max-duration"));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 6s);
}

// gRPC's own parsing answers such bytes INTERNAL with an empty message on unary calls, and on a stream
// takes them for the client's half-close.
TEST_F(HostileClientsTest, BytesThatAreNotAMessageAreInvalidArgumentNamingWhatWasExpected) {
  {
    RawCall tune(channel_, "/comot.v1.TuningService/Tune");
    ASSERT_TRUE(tune.Write(kNotProtobuf));
    const grpc::Status status = tune.Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr("not a valid protobuf message for comot.v1.TuningService/Tune"));
  }
  {
    RawCall upload(channel_, "/comot.v1.TelemetryService/Upload");
    ASSERT_TRUE(upload.Write(Serialized(PresetWindow("garbler", 1))));
    upload.Write(kNotProtobuf);
    const grpc::Status status = upload.Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr("message 2 of comot.v1.TelemetryService/Upload is not a valid "
                                                  "comot.v1.TelemetryWindow"));
    v1::GetSenderRequest sender;
    sender.set_gateway_id("garbler");
    v1::Sender answer;
    ASSERT_TRUE(telemetry_->GetSender(Context().get(), sender, &answer).ok());
    EXPECT_EQ(answer.last_sequence(), 1u);  // the window before the bad bytes is kept
  }
  for (const char* method : {"/comot.v1.GatewayService/Connect", "/comot.v1.TuningService/TuneLive",
                             "/comot.v1.JobService/WatchJob"}) {
    RawCall call(channel_, method);
    call.Write(kNotProtobuf);
    const grpc::Status status = call.Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT) << method << ": " << status.error_message();
    EXPECT_THAT(status.error_message(), HasSubstr("message 1 of")) << method;
  }
}

TEST_F(HostileClientsTest, AGatewayWhoseSoftwareNameWouldForgeLogLinesIsRefused) {
  auto context = Context();
  auto stream = gateway_->Connect(context.get());
  v1::GatewayMessage message;
  v1::Register* registration = message.mutable_register_();
  registration->set_gateway_id("forger");
  registration->set_platform(std::string(kSphero));
  registration->set_robots(3);
  registration->set_arena_width(2.0);
  registration->set_arena_height(2.0);
  registration->set_software("gw/1.0\n[2026-12-18 00:00:00.000] [info] gateway admin connected");
  ASSERT_TRUE(stream->Write(message));
  v1::ServerMessage answer;
  EXPECT_FALSE(stream->Read(&answer));
  const grpc::Status status = stream->Finish();
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("register.software"));
}

// 16 connections (all civetweb's threads here) sending a body slowly without the token used to hold
// /healthz off for as long as they liked: the body was read before the token was checked.
TEST_F(HostileClientsTest, SlowBodiesWithoutTheTokenAreRefusedBeforeTheyAreRead) {
  std::vector<std::unique_ptr<RawConnection>> slow;
  for (int i = 0; i < 16; ++i) {
    slow.push_back(std::make_unique<RawConnection>(server_->http_port()));
    ASSERT_TRUE(slow.back()->connected());
    ASSERT_TRUE(slow.back()->Send("POST /v1/platforms/spherobolt/libraries:rebuild HTTP/1.1\r\nHost: x\r\n"
                                  "Content-Length: 100000\r\n\r\n{"));
  }
  for (auto& connection : slow) {
    const std::string answer = connection->Receive(5s);
    EXPECT_THAT(answer, HasSubstr("401")) << answer;
  }
  EXPECT_EQ(Http("GET", "/healthz", "", "").status, 200);
}

// A body that trickles in, from a caller with the token, is cut off at the request timeout with 408,
// and idle or half-sent requests are closed at it too, so none holds a connection for long.
TEST_F(HostileClientsTest, RequestsThatArriveTooSlowlyAreCutOffAtTheRequestTimeout) {
  RawConnection trickle(server_->http_port());
  ASSERT_TRUE(trickle.Send("POST /v1/platforms/spherobolt:tune HTTP/1.1\r\nHost: x\r\nAuthorization: Bearer " + std::string(kToken) +
                           "\r\nContent-Length: 1000\r\n\r\n{"));
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < 20 && trickle.Send(" "); ++i) std::this_thread::sleep_for(100ms);  // 2 s, 20 of 1000 bytes
  const std::string answer = trickle.Receive(5s);
  EXPECT_THAT(answer, HasSubstr("408")) << answer;
  EXPECT_THAT(answer, HasSubstr("--http-request-timeout"));
  EXPECT_LT(std::chrono::steady_clock::now() - start, 4s);

  std::vector<std::unique_ptr<RawConnection>> idle;
  for (int i = 0; i < 16; ++i) {
    idle.push_back(std::make_unique<RawConnection>(server_->http_port()));
    idle.back()->Send(i % 2 == 0 ? "" : "GET /healthz HTTP/1.1\r\nHo");
  }
  const auto idle_start = std::chrono::steady_clock::now();
  EXPECT_EQ(Http("GET", "/healthz", "", "").status, 200);
  EXPECT_LT(std::chrono::steady_clock::now() - idle_start, 3s);
}

}  // namespace
}  // namespace comot::server::testing
