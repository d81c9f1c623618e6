// comotd the program: started as a child process with the flags a user (or comotctl's test script)
// passes, it prints its addresses, serves, drains an open stream on SIGTERM and exits 0, and keeps
// everything in its database for the next start. Bad flags exit 2 naming the flag; tokens never
// reach the logs.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include <regex>
#include <sstream>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/child_process.h"
#include "server/comotd_test_support.h"

namespace comot::server::testing {
namespace {

using ::testing::HasSubstr;
using namespace std::chrono_literals;

// comotd as a child process, and the addresses it prints.
class ComotdProcess {
 public:
  ComotdProcess(const std::filesystem::path& dir, std::vector<std::string> args)
      : process_(COMOTD_BINARY, dir, "comotd", std::move(args)) {}

  // Waits for the printed addresses; false if the process ended or printed none within 10 s.
  bool WaitUntilServing() {
    const std::regex both(R"(gRPC (\S+)[\s\S]*HTTP http://127\.0\.0\.1:(\d+))");
    const std::optional<std::vector<std::string>> found = process_.WaitForOutput(both, 10s);
    if (!found) return false;
    grpc_address_ = (*found)[1];
    http_port_ = std::stoi((*found)[2]);
    return true;
  }

  void Signal(int signal_number) const { process_.Signal(signal_number); }
  bool HasExited(std::chrono::milliseconds timeout) { return process_.HasExited(timeout); }
  int exit_code() const { return process_.exit_code(); }
  const std::string& grpc_address() const { return grpc_address_; }
  int http_port() const { return http_port_; }
  std::string out() const { return process_.out(); }
  std::string err() const { return process_.err(); }

 private:
  ::comot::testing::ChildProcess process_;
  std::string grpc_address_;
  int http_port_ = 0;
};

class ComotdProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::ofstream(dir_.path() / "token") << kToken << "\n";
    std::filesystem::permissions(dir_.path() / "token",
                                 std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  }

  // The flags comotctl's server test passes.
  std::vector<std::string> Flags() const {
    return {"--grpc-listen", "127.0.0.1:0", "--http-listen", "127.0.0.1:0", "--db",
            (dir_.path() / "comot.db").string(), "--token-file", (dir_.path() / "token").string(),
            "--log-level", "debug"};
  }

  std::unique_ptr<ComotdProcess> Start() {
    auto process = std::make_unique<ComotdProcess>(dir_.path(), Flags());
    EXPECT_TRUE(process->WaitUntilServing()) << process->err();
    channel_ = grpc::CreateChannel(process->grpc_address(), grpc::InsecureChannelCredentials());
    library_ = v1::LibraryService::NewStub(channel_);
    telemetry_ = v1::TelemetryService::NewStub(channel_);
    return process;
  }

  // Like a client that has finished (comotctl exiting): the connection closes first. An idle
  // connection left open would delay the server's drain until the client's transport next polls it.
  void Stop(ComotdProcess& process) {
    library_.reset();
    telemetry_.reset();
    channel_.reset();
    process.Signal(SIGTERM);
    ASSERT_TRUE(process.HasExited(10s));
    EXPECT_EQ(process.exit_code(), 0) << process.err();
  }

  v1::Behaviour Behaviour(std::string_view name) {
    v1::ListBehavioursRequest request;
    request.set_platform(std::string(kSphero));
    v1::ListBehavioursResponse response;
    EXPECT_TRUE(library_->ListBehaviours(Context().get(), request, &response).ok());
    for (const v1::Behaviour& b : response.behaviours()) {
      if (b.name() == name) return b;
    }
    ADD_FAILURE() << "no behaviour " << name;
    return {};
  }

  static v1::TelemetryWindow Window(const v1::Behaviour& behaviour, std::uint64_t sequence) {
    v1::TelemetryWindow window;
    window.set_gateway_id("process-test");
    window.set_sequence(sequence);
    window.set_platform(behaviour.platform());
    window.set_behaviour_id(behaviour.id());
    AddFrames(RecordSphero(*ParamsFromProto(behaviour.params(), "params"), kRecordingTicks, sequence),
              window.mutable_frames());
    return window;
  }

  v1::ListLibraryVersionsResponse Versions() {
    v1::ListLibraryVersionsRequest request;
    request.set_platform(std::string(kSphero));
    v1::ListLibraryVersionsResponse response;
    EXPECT_TRUE(library_->ListLibraryVersions(Context().get(), request, &response).ok());
    return response;
  }

  TestTempDir dir_;
  std::shared_ptr<grpc::Channel> channel_;
  std::unique_ptr<v1::LibraryService::Stub> library_;
  std::unique_ptr<v1::TelemetryService::Stub> telemetry_;
};

TEST_F(ComotdProcessTest, DataPersistsAcrossARestartOfTheProcess) {
  std::unique_ptr<ComotdProcess> comotd = Start();
  EXPECT_THAT(comotd->out(), HasSubstr("comotd " COMOT_VERSION " serving"));
  std::uint64_t sequence = 0;
  for (const char* name : {"SR1", "SR2", "SR3", "SC1", "SC2", "SC3"}) {
    v1::WindowAck ack;
    ASSERT_TRUE(telemetry_->UploadWindow(Context().get(), Window(Behaviour(name), ++sequence), &ack).ok());
  }
  v1::RebuildLibraryRequest rebuild;
  rebuild.set_platform(std::string(kSphero));
  rebuild.set_activate(true);
  v1::LibraryVersion version;
  ASSERT_TRUE(library_->RebuildLibrary(Context().get(), rebuild, &version).ok());
  rebuild.set_mode("paper");
  ASSERT_TRUE(library_->RebuildLibrary(Context().get(), rebuild, &version).ok());
  v1::SetActiveVersionRequest rollback;
  rollback.set_platform(std::string(kSphero));
  rollback.set_version(1);
  v1::SetActiveVersionResponse rolled_back;
  ASSERT_TRUE(library_->SetActiveVersion(Context().get(), rollback, &rolled_back).ok());
  const std::string versions_before = Json(Versions());
  Stop(*comotd);

  comotd = Start();
  const v1::ListLibraryVersionsResponse versions = Versions();
  EXPECT_EQ(Json(versions), versions_before);
  ASSERT_EQ(versions.versions_size(), 2);
  EXPECT_EQ(versions.versions(0).mode(), "paper");
  EXPECT_TRUE(versions.versions(1).active());
  EXPECT_EQ(Behaviour("SC2").window_count(), 1u);
  v1::WindowAck retry;
  ASSERT_TRUE(telemetry_->UploadWindow(Context().get(), Window(Behaviour("SC2"), 5), &retry).ok());
  EXPECT_EQ(retry.result(), v1::WindowAck::DUPLICATE);
  Stop(*comotd);
  EXPECT_THAT(comotd->err(), ::testing::Not(HasSubstr(kToken)));
}

TEST_F(ComotdProcessTest, SigtermDrainsAnOpenUploadStream) {
  std::unique_ptr<ComotdProcess> comotd = Start();
  const v1::Behaviour sc1 = Behaviour("SC1");
  v1::UploadSummary summary;
  auto context = Context();
  std::unique_ptr<grpc::ClientWriter<v1::TelemetryWindow>> upload = telemetry_->Upload(context.get(), &summary);
  ASSERT_TRUE(upload->Write(Window(sc1, 1)));
  comotd->Signal(SIGTERM);
  std::this_thread::sleep_for(200ms);
  EXPECT_FALSE(comotd->HasExited(0ms));  // waiting for the stream
  ASSERT_TRUE(upload->Write(Window(sc1, 2)));
  upload->WritesDone();
  ASSERT_TRUE(upload->Finish().ok());
  EXPECT_EQ(summary.accepted(), 2u);
  ASSERT_TRUE(comotd->HasExited(10s));
  EXPECT_EQ(comotd->exit_code(), 0) << comotd->err();
  EXPECT_THAT(comotd->err(), HasSubstr("draining"));

  comotd = Start();
  EXPECT_EQ(Behaviour("SC1").window_count(), 2u);
  Stop(*comotd);
}

TEST_F(ComotdProcessTest, BadFlagsExitWithTwoNamingTheFlag) {
  std::vector<std::string> flags = Flags();
  flags[3] = "[::1]:8080";  // --http-listen
  ComotdProcess comotd(dir_.path(), flags);
  ASSERT_TRUE(comotd.HasExited(10s));
  EXPECT_EQ(comotd.exit_code(), 2);
  EXPECT_THAT(comotd.err(), HasSubstr("--http-listen"));
}

}  // namespace
}  // namespace comot::server::testing
