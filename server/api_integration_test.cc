// comotd's API on loopback with real clients: every unary method answers the same over gRPC and its
// HTTP twin, streams (Upload, TuneLive) work end to end, each error class comes back with the right
// code on both front ends and changes nothing, mutating calls need the token, telemetry retries are
// idempotent, and the metrics count what happened.
#include <fcntl.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "server/comotd_test_support.h"

namespace comot::server::testing {
namespace {

using ::testing::HasSubstr;

class ApiTest : public ComotdTest {
 protected:
  // Stored windows for every Sphero preset and an active library built from them (version 1).
  void SetUpLibrary() {
    const v1::UploadSummary summary = UploadPresetWindows();
    ASSERT_EQ(summary.accepted(), 12u);
    ASSERT_EQ(Rebuild().version(), 1);
  }

  static v1::SwarmParams Params(const v1::Behaviour& behaviour) { return behaviour.params(); }

  v1::TuneRequest TuneOf(std::string_view behaviour) {
    v1::TuneRequest request;
    request.set_platform(std::string(kSphero));
    *request.mutable_current_params() = Behaviour(behaviour).params();
    request.set_seed(7);
    return request;
  }

  static std::string Body(const google::protobuf::Message& message) { return Json(message); }

  // The JSON of an answer without the fields that differ between two otherwise equal mutations.
  static nlohmann::json Without(const std::string& json, std::initializer_list<const char*> fields) {
    nlohmann::json value = nlohmann::json::parse(json);
    for (const char* field : fields) value.erase(field);
    return value;
  }
};

TEST_F(ApiTest, ReadsAnswerTheSameOverGrpcAndHttp) {
  SetUpLibrary();
  {
    v1::ListPlatformsResponse response;
    const grpc::Status status = library_->ListPlatforms(Context().get(), {}, &response);
    ASSERT_EQ(response.platforms_size(), 2);
    EXPECT_EQ(response.platforms(1).description().name(), kSphero);
    EXPECT_EQ(response.platforms(1).active_library_version(), 1);
    ExpectSameAnswer(status, response, Http("GET", "/v1/platforms"));
  }
  {
    v1::GetPlatformRequest request;
    request.set_platform("pioneer3dx");
    v1::Platform response;
    const grpc::Status status = library_->GetPlatform(Context().get(), request, &response);
    EXPECT_EQ(response.description().agent_count(), 8u);
    EXPECT_EQ(response.behaviours().random(), 6u);
    // The body and the ground truth's criteria travel with the description.
    EXPECT_EQ(response.description().physics().body_length(), 0.485);
    EXPECT_EQ(response.description().collective().link_length(), 4.0);
    EXPECT_EQ(response.description().collective().min_group_share(), 0.75);
    ExpectSameAnswer(status, response, Http("GET", "/v1/platforms/pioneer3dx"));
  }
  {
    v1::ListBehavioursRequest request;
    request.set_platform(std::string(kSphero));
    request.set_label(v1::LABEL_COLLECTIVE);
    request.set_page_size(4);
    v1::ListBehavioursResponse first;
    grpc::Status status = library_->ListBehaviours(Context().get(), request, &first);
    ASSERT_EQ(first.behaviours_size(), 4);
    EXPECT_EQ(first.behaviours(0).name(), "SC1");
    EXPECT_EQ(first.behaviours(0).window_count(), 1u);
    ExpectSameAnswer(status, first,
                     Http("GET", "/v1/platforms/spherobolt/behaviours?label=LABEL_COLLECTIVE&page_size=4"));
    request.set_page_token(first.next_page_token());
    v1::ListBehavioursResponse second;
    status = library_->ListBehaviours(Context().get(), request, &second);
    ASSERT_EQ(second.behaviours_size(), 2);
    EXPECT_EQ(second.behaviours(1).name(), "SC6");
    EXPECT_TRUE(second.next_page_token().empty());
    ExpectSameAnswer(status, second,
                     Http("GET", "/v1/platforms/spherobolt/behaviours?label=LABEL_COLLECTIVE&pageSize=4&pageToken=" +
                                     first.next_page_token()));
  }
  Rebuild(/*activate=*/false);
  {
    v1::ListLibraryVersionsRequest request;
    request.set_platform(std::string(kSphero));
    v1::ListLibraryVersionsResponse response;
    const grpc::Status status = library_->ListLibraryVersions(Context().get(), request, &response);
    ASSERT_EQ(response.versions_size(), 2);
    EXPECT_EQ(response.versions(0).version(), 2);  // newest first
    EXPECT_FALSE(response.versions(0).active());
    EXPECT_TRUE(response.versions(1).active());
    EXPECT_EQ(response.versions(1).origin(), "rebuild");
    EXPECT_EQ(response.versions(1).counts().collective(), 6u);
    ExpectSameAnswer(status, response, Http("GET", "/v1/platforms/spherobolt/libraries"));
  }
  {
    v1::GetLibraryVersionRequest request;
    request.set_platform(std::string(kSphero));
    request.set_version(2);
    v1::LibraryVersion response;
    grpc::Status status = library_->GetLibraryVersion(Context().get(), request, &response);
    EXPECT_EQ(response.robot_to_boid().parameters_size(), 11);
    EXPECT_GT(response.robot_to_boid().features_size(), 0);
    EXPECT_EQ(response.balance(), "class_balanced");
    EXPECT_GT(response.metrics().robot_rows(), 0u);
    EXPECT_TRUE(response.library_json().empty());
    ExpectSameAnswer(status, response, Http("GET", "/v1/platforms/spherobolt/libraries/2"));

    request.clear_version();  // the active one
    request.set_include_library_json(true);
    status = library_->GetLibraryVersion(Context().get(), request, &response);
    EXPECT_EQ(response.version(), 1);
    EXPECT_FALSE(response.library_json().empty());
    ExpectSameAnswer(status, response, Http("GET", "/v1/platforms/spherobolt/library?include_library_json=true"));
  }
  {
    v1::ExportLibraryRequest request;
    request.set_platform(std::string(kSphero));
    request.set_version(1);
    v1::ExportLibraryResponse response;
    const grpc::Status status = library_->ExportLibrary(Context().get(), request, &response);
    EXPECT_THAT(response.library_json(), HasSubstr("spherobolt"));
    ExpectSameAnswer(status, response, Http("GET", "/v1/platforms/spherobolt/libraries/1:export"));
  }
  {
    v1::GetGrowthHistoryRequest request;
    request.set_platform(std::string(kSphero));
    v1::GetGrowthHistoryResponse response;
    const grpc::Status status = library_->GetGrowthHistory(Context().get(), request, &response);
    EXPECT_EQ(response.steps_size(), 0);
    ExpectSameAnswer(status, response, Http("GET", "/v1/platforms/spherobolt/growth"));
  }
  {
    v1::ListJobsResponse response;
    const grpc::Status status = jobs_->ListJobs(Context().get(), {}, &response);
    EXPECT_EQ(response.jobs_size(), 0);
    ExpectSameAnswer(status, response, Http("GET", "/v1/jobs"));
  }
  {
    v1::TuneResponse response;
    const grpc::Status status = tuning_->Tune(Context().get(), TuneOf("SR1"), &response);
    ASSERT_TRUE(status.ok()) << status.error_message();
    EXPECT_EQ(response.steps(), 10u);
    EXPECT_EQ(response.reward_trace_size(), 10);
    EXPECT_EQ(response.library_version(), 1);
    // The wall time differs between two calls; everything else is determined by the seed.
    const TestHttpResponse http = Http("POST", "/v1/platforms/spherobolt:tune", Body(TuneOf("SR1")));
    ASSERT_EQ(http.status, 200) << http.body;
    EXPECT_EQ(Without(http.body, {"seconds"}), Without(Json(response), {"seconds"}));
  }
}

TEST_F(ApiTest, MutationsAnswerTheSameOverGrpcAndHttp) {
  SetUpLibrary();
  {
    v1::CreatePlatformRequest request;
    v1::GetPlatformRequest get;
    get.set_platform(std::string(kSphero));
    v1::Platform sphero;
    ASSERT_TRUE(library_->GetPlatform(Context().get(), get, &sphero).ok());
    *request.mutable_description() = sphero.description();
    request.mutable_description()->set_name("sphero-lab2");
    const TestHttpResponse created = Http("POST", "/v1/platforms", Body(request));
    get.set_platform("sphero-lab2");
    v1::Platform stored;
    ExpectSameAnswer(library_->GetPlatform(Context().get(), get, &stored), stored, created);
    EXPECT_EQ(stored.behaviours().random() + stored.behaviours().collective(), 0u);
    EXPECT_EQ(stored.description().collective().link_length(), 60.0);  // kept as created
    EXPECT_EQ(stored.description().physics().max_deceleration(), sphero.description().physics().max_deceleration());

    request.mutable_description()->set_name("sphero-lab3");
    v1::Platform by_grpc;
    ASSERT_TRUE(library_->CreatePlatform(Context().get(), request, &by_grpc).ok());
    EXPECT_EQ(Without(Json(by_grpc), {"createdAt", "description"}), Without(created.body, {"createdAt", "description"}));
  }
  {
    // A retried window: the HTTP retry and a later gRPC retry both see DUPLICATE of the same behaviour.
    const v1::TelemetryWindow window = Window(Behaviour("SC2"), "retrier", 1);
    v1::WindowAck first;
    ASSERT_TRUE(telemetry_->UploadWindow(Context().get(), window, &first).ok());
    EXPECT_EQ(first.result(), v1::WindowAck::ACCEPTED);
    const TestHttpResponse http = Http("POST", "/v1/platforms/spherobolt/windows", Body(window));
    v1::WindowAck retry;
    const grpc::Status status = telemetry_->UploadWindow(Context().get(), window, &retry);
    EXPECT_EQ(retry.result(), v1::WindowAck::DUPLICATE);
    EXPECT_EQ(retry.behaviour_id(), first.behaviour_id());
    ExpectSameAnswer(status, retry, http);
  }
  {
    // What the server holds from a sender: where a sender without its own buffer continues.
    v1::GetSenderRequest request;
    request.set_gateway_id("retrier");
    v1::Sender sender;
    ExpectSameAnswer(telemetry_->GetSender(Context().get(), request, &sender), sender, Http("GET", "/v1/senders/retrier"));
    EXPECT_EQ(sender.gateway_id(), "retrier");
    EXPECT_EQ(sender.last_sequence(), 1u);
    request.set_gateway_id("never-heard-of");
    ASSERT_TRUE(telemetry_->GetSender(Context().get(), request, &sender).ok());
    EXPECT_EQ(sender.last_sequence(), 0u);
    request.set_gateway_id("");
    const grpc::Status refused = telemetry_->GetSender(Context().get(), request, &sender);
    EXPECT_EQ(refused.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(refused.error_message(), HasSubstr("gateway_id"));
  }
  {
    v1::RebuildLibraryRequest request;
    request.set_platform(std::string(kSphero));
    request.set_mode("paper");
    v1::LibraryVersion by_grpc;
    ASSERT_TRUE(library_->RebuildLibrary(Context().get(), request, &by_grpc).ok());
    const TestHttpResponse http = Http("POST", "/v1/platforms/spherobolt/libraries:rebuild", Body(request));
    ASSERT_EQ(http.status, 200) << http.body;
    EXPECT_EQ(by_grpc.version(), 2);
    EXPECT_EQ(by_grpc.mode(), "paper");
    EXPECT_EQ(nlohmann::json::parse(http.body)["version"], "3");
    // Two builds of the same data differ only in when they happened and how long they took.
    EXPECT_EQ(Without(http.body, {"version", "createdAt", "metrics"}),
              Without(Json(by_grpc), {"version", "createdAt", "metrics"}));
    EXPECT_EQ(nlohmann::json::parse(http.body)["metrics"]["robotRows"], Without(Json(by_grpc), {})["metrics"]["robotRows"]);
    EXPECT_GT(by_grpc.metrics().robot_rows(), 0u);
    EXPECT_GT(by_grpc.metrics().build_seconds(), 0.0);
    EXPECT_GT(by_grpc.window_count(), 0u);
    EXPECT_EQ(by_grpc.balance(), "class_balanced");
  }
  {
    v1::SetActiveVersionRequest request;
    request.set_platform(std::string(kSphero));
    request.set_version(3);
    v1::SetActiveVersionResponse first;
    ASSERT_TRUE(library_->SetActiveVersion(Context().get(), request, &first).ok());
    EXPECT_EQ(first.previous_version(), 1);
    EXPECT_TRUE(first.active().active());
    // Activating the active version again is the same answer on both front ends.
    const TestHttpResponse http = Http("POST", "/v1/platforms/spherobolt/libraries/3:activate");
    v1::SetActiveVersionResponse again;
    ExpectSameAnswer(library_->SetActiveVersion(Context().get(), request, &again), again, http);
    EXPECT_EQ(again.previous_version(), 3);
  }
  {
    v1::ExportLibraryRequest export_request;
    export_request.set_platform(std::string(kSphero));
    export_request.set_version(1);
    v1::ExportLibraryResponse exported;
    ASSERT_TRUE(library_->ExportLibrary(Context().get(), export_request, &exported).ok());
    v1::ImportLibraryRequest request;
    request.set_platform(std::string(kSphero));
    request.set_library_json(exported.library_json());
    v1::LibraryVersion by_grpc;
    ASSERT_TRUE(library_->ImportLibrary(Context().get(), request, &by_grpc).ok());
    EXPECT_EQ(by_grpc.origin(), "import");
    EXPECT_EQ(by_grpc.version(), 4);
    const TestHttpResponse http = Http("POST", "/v1/platforms/spherobolt/libraries:import", Body(request));
    ASSERT_EQ(http.status, 200) << http.body;
    EXPECT_EQ(Without(http.body, {"version", "createdAt"}), Without(Json(by_grpc), {"version", "createdAt"}));
  }
  {
    // No gateway is connected: growth cannot start, on either front end.
    v1::GrowLibraryRequest request;
    request.set_platform(std::string(kSphero));
    v1::Job job;
    const grpc::Status status = library_->GrowLibrary(Context().get(), request, &job);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
    EXPECT_THAT(status.error_message(), HasSubstr("no gateway connected"));
    ExpectSameAnswer(status, job, Http("POST", "/v1/platforms/spherobolt/libraries:grow", Body(request)));
  }
  {
    v1::CancelJobRequest request;
    request.set_job_id("0123456789abcdef");
    v1::Job job;
    const grpc::Status status = jobs_->CancelJob(Context().get(), request, &job);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
    ExpectSameAnswer(status, job, Http("POST", "/v1/jobs/0123456789abcdef:cancel"));
    v1::GetJobRequest get;
    get.set_job_id("0123456789abcdef");
    ExpectSameAnswer(jobs_->GetJob(Context().get(), get, &job), job, Http("GET", "/v1/jobs/0123456789abcdef"));
  }
}

TEST_F(ApiTest, InvalidArgumentNamesTheFieldOnBothFrontEnds) {
  const v1::Behaviour sc1 = Behaviour("SC1");
  const auto expect_invalid = [&](const v1::TelemetryWindow& window, const std::string& message) {
    v1::WindowAck ack;
    const grpc::Status status = telemetry_->UploadWindow(Context().get(), window, &ack);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(status.error_message(), HasSubstr(message));
    ExpectSameAnswer(status, ack, Http("POST", "/v1/platforms/spherobolt/windows", Body(window)));
  };
  v1::TelemetryWindow window = Window(sc1, "bad", 1);
  window.mutable_frames(2)->mutable_robots(1)->set_vx(std::numeric_limits<double>::quiet_NaN());
  expect_invalid(window, "frames[2].robots[1].vx is not a finite number");

  window = Window(sc1, "bad", 1);
  window.mutable_frames(3)->mutable_robots()->RemoveLast();
  expect_invalid(window, "frames[3].robots has 2 entries, platform spherobolt has 3 agents");

  window = Window(sc1, "bad", 1);
  *window.mutable_params() = sc1.params();
  window.mutable_params()->clear_rs();
  expect_invalid(window, "params.rs is missing");

  // JSON spells a non-finite number as a string; it reaches the same check.
  nlohmann::json json = nlohmann::json::parse(Body(Window(sc1, "bad", 1)));
  json["frames"][0]["robots"][0]["x"] = "Infinity";
  const TestHttpResponse http = Http("POST", "/v1/platforms/spherobolt/windows", json.dump());
  EXPECT_EQ(http.status, 400);
  EXPECT_THAT(http.body, HasSubstr("frames[0].robots[0].x is not a finite number"));

  v1::CreatePlatformRequest create;
  v1::PlatformDescription* d = create.mutable_description();
  d->set_name("rover");
  d->set_agent_count(4);
  d->set_arena_width(10);
  d->set_arena_height(10);
  d->set_tick_seconds(0.1);
  d->set_length_unit("m");
  d->set_speed_unit("m/s");
  v1::Platform platform;
  grpc::Status status = library_->CreatePlatform(Context().get(), create, &platform);
  EXPECT_THAT(status.error_message(), HasSubstr("description.bounds.ws is missing"));
  ExpectSameAnswer(status, platform, Http("POST", "/v1/platforms", Body(create)));

  v1::RebuildLibraryRequest rebuild;
  rebuild.set_platform(std::string(kSphero));
  rebuild.set_view("raw13");
  v1::LibraryVersion version;
  status = library_->RebuildLibrary(Context().get(), rebuild, &version);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("view: 'raw13' is not one of recognition, raw12"));
  ExpectSameAnswer(status, version, Http("POST", "/v1/platforms/spherobolt/libraries:rebuild", Body(rebuild)));
  // The contract does not offer DESIGN's seven-feature view: no knowledge base of comotd reads it.
  rebuild.set_view("recognition7");
  status = library_->RebuildLibrary(Context().get(), rebuild, &version);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(status.error_message(), "view: 'recognition7' is not one of recognition, raw12");
  ExpectSameAnswer(status, version, Http("POST", "/v1/platforms/spherobolt/libraries:rebuild", Body(rebuild)));
  rebuild.set_view("");
  rebuild.set_configuration("affine");
  status = library_->RebuildLibrary(Context().get(), rebuild, &version);
  EXPECT_THAT(status.error_message(), HasSubstr("configuration: 'affine' is not one of grounded, algorithm1, bounds"));
  ExpectSameAnswer(status, version, Http("POST", "/v1/platforms/spherobolt/libraries:rebuild", Body(rebuild)));

  v1::GrowLibraryRequest grow;
  grow.set_platform(std::string(kSphero));
  grow.set_verification("trust_me");
  v1::Job job;
  status = library_->GrowLibrary(Context().get(), grow, &job);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("verification: 'trust_me' is not one of ground_truth, none"));
  ExpectSameAnswer(status, job, Http("POST", "/v1/platforms/spherobolt/libraries:grow", Body(grow)));
  grow.set_verification("");
  grow.set_view("recognition7");
  status = library_->GrowLibrary(Context().get(), grow, &job);
  EXPECT_EQ(status.error_message(), "view: 'recognition7' is not one of recognition, raw12");
  ExpectSameAnswer(status, job, Http("POST", "/v1/platforms/spherobolt/libraries:grow", Body(grow)));

  // A misspelt JSON field is refused rather than ignored.
  EXPECT_EQ(Http("POST", "/v1/platforms/spherobolt/libraries:rebuild", R"({"activte": true})").status, 400);
}

TEST_F(ApiTest, NotFoundAlreadyExistsAndFailedPreconditionOnBothFrontEnds) {
  v1::GetPlatformRequest get;
  get.set_platform("roomba");
  v1::Platform platform;
  grpc::Status status = library_->GetPlatform(Context().get(), get, &platform);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  ExpectSameAnswer(status, platform, Http("GET", "/v1/platforms/roomba"));

  v1::GetLibraryVersionRequest version_request;
  version_request.set_platform(std::string(kSphero));
  version_request.set_version(99);
  v1::LibraryVersion version;
  status = library_->GetLibraryVersion(Context().get(), version_request, &version);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::NOT_FOUND);
  ExpectSameAnswer(status, version, Http("GET", "/v1/platforms/spherobolt/libraries/99"));

  v1::GetPlatformRequest sphero;
  sphero.set_platform(std::string(kSphero));
  ASSERT_TRUE(library_->GetPlatform(Context().get(), sphero, &platform).ok());
  v1::CreatePlatformRequest create;
  *create.mutable_description() = platform.description();
  status = library_->CreatePlatform(Context().get(), create, &platform);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::ALREADY_EXISTS);
  ExpectSameAnswer(status, platform, Http("POST", "/v1/platforms", Body(create)));

  // A sequence reused for other data is a conflict, not a duplicate.
  v1::WindowAck ack;
  ASSERT_TRUE(telemetry_->UploadWindow(Context().get(), Window(Behaviour("SC1"), "reuser", 5), &ack).ok());
  const v1::TelemetryWindow other = Window(Behaviour("SC2"), "reuser", 5);
  status = telemetry_->UploadWindow(Context().get(), other, &ack);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::ALREADY_EXISTS);
  ExpectSameAnswer(status, ack, Http("POST", "/v1/platforms/spherobolt/windows", Body(other)));

  // Tuning needs a library.
  v1::TuneRequest tune;
  tune.set_platform(std::string(kSphero));
  *tune.mutable_current_params() = Behaviour("SR1").params();
  v1::TuneResponse tuned;
  status = tuning_->Tune(Context().get(), tune, &tuned);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_THAT(status.error_message(), HasSubstr("has no active library version"));
  const TestHttpResponse http = Http("POST", "/v1/platforms/spherobolt:tune", Body(tune));
  EXPECT_EQ(http.status, 412);
  ExpectSameAnswer(status, tuned, http);

  // So does a rebuild for a platform without telemetry.
  v1::RebuildLibraryRequest rebuild;
  rebuild.set_platform("pioneer3dx");
  status = library_->RebuildLibrary(Context().get(), rebuild, &version);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  ExpectSameAnswer(status, version, Http("POST", "/v1/platforms/pioneer3dx/libraries:rebuild"));
}

TEST_F(ApiTest, MutatingCallsNeedTheTokenOnBothFrontEnds) {
  SetUpLibrary();
  const std::string wrong = "not-the-token";
  for (const std::string_view token : {std::string_view(), std::string_view(wrong)}) {
    SCOPED_TRACE(token.empty() ? "no token" : "wrong token");
    const auto expect_refused = [&](const grpc::Status& status) {
      EXPECT_EQ(status.error_code(), grpc::StatusCode::UNAUTHENTICATED) << status.error_message();
      EXPECT_THAT(status.error_message(), ::testing::Not(HasSubstr(kToken)));
    };
    v1::Platform platform;
    v1::CreatePlatformRequest create;
    expect_refused(library_->CreatePlatform(Context(token).get(), create, &platform));
    v1::LibraryVersion version;
    v1::RebuildLibraryRequest rebuild;
    rebuild.set_platform(std::string(kSphero));
    expect_refused(library_->RebuildLibrary(Context(token).get(), rebuild, &version));
    v1::SetActiveVersionRequest activate;
    activate.set_platform(std::string(kSphero));
    activate.set_version(1);
    v1::SetActiveVersionResponse activated;
    expect_refused(library_->SetActiveVersion(Context(token).get(), activate, &activated));
    v1::ImportLibraryRequest import;
    expect_refused(library_->ImportLibrary(Context(token).get(), import, &version));
    v1::Job job;
    expect_refused(library_->GrowLibrary(Context(token).get(), {}, &job));
    expect_refused(jobs_->CancelJob(Context(token).get(), {}, &job));
    v1::WindowAck ack;
    const v1::TelemetryWindow window = Window(Behaviour("SC3"), "intruder", 1);
    expect_refused(telemetry_->UploadWindow(Context(token).get(), window, &ack));
    grpc::Status upload;
    Upload({window}, token, &upload);
    expect_refused(upload);
    auto context = Context(token);
    auto gateway = gateway_->Connect(context.get());
    v1::GatewayMessage hello;
    hello.mutable_register_()->set_gateway_id("intruder");
    gateway->Write(hello);
    gateway->WritesDone();
    expect_refused(gateway->Finish());
    // Reads need it too: this server runs without --allow-anonymous-reads.
    v1::ListPlatformsResponse platforms;
    expect_refused(library_->ListPlatforms(Context(token).get(), {}, &platforms));

    for (const auto& [method, target] : std::vector<std::pair<std::string, std::string>>{
             {"POST", "/v1/platforms"},
             {"POST", "/v1/platforms/spherobolt/libraries:rebuild"},
             {"POST", "/v1/platforms/spherobolt/libraries:grow"},
             {"POST", "/v1/platforms/spherobolt/libraries/1:activate"},
             {"POST", "/v1/platforms/spherobolt/libraries:import"},
             {"POST", "/v1/platforms/spherobolt/windows"},
             {"POST", "/v1/jobs/0123456789abcdef:cancel"},
             {"GET", "/v1/platforms"},
         }) {
      const TestHttpResponse http = Http(method, target, method == "POST" ? "{}" : "", token);
      EXPECT_EQ(http.status, 401) << method << " " << target;
      EXPECT_THAT(http.body, ::testing::Not(HasSubstr(kToken)));
    }
  }
  // Nothing of it happened.
  EXPECT_EQ(Behaviour("SC3").window_count(), 1u);
  v1::ListLibraryVersionsRequest list;
  list.set_platform(std::string(kSphero));
  v1::ListLibraryVersionsResponse versions;
  ASSERT_TRUE(library_->ListLibraryVersions(Context().get(), list, &versions).ok());
  EXPECT_EQ(versions.versions_size(), 1);
}

TEST_F(ApiTest, RejectedRequestsChangeNothing) {
  SetUpLibrary();
  const auto snapshot = [&] {
    return Http("GET", "/v1/platforms").body + Http("GET", "/v1/platforms/spherobolt/behaviours").body +
           Http("GET", "/v1/platforms/spherobolt/libraries").body + Http("GET", "/v1/jobs").body;
  };
  const std::string before = snapshot();

  v1::TelemetryWindow window = Window(Behaviour("SC1"), "rejected", 1);
  *window.mutable_params() = Behaviour("SC1").params();  // a new behaviour would be filed under these…
  window.mutable_params()->set_ws(0.123456);
  window.mutable_frames(5)->mutable_robots(0)->set_y(std::numeric_limits<double>::infinity());  // …but the window is bad
  EXPECT_EQ(Http("POST", "/v1/platforms/spherobolt/windows", Body(window)).status, 400);
  v1::WindowAck ack;
  EXPECT_FALSE(telemetry_->UploadWindow(Context().get(), window, &ack).ok());
  EXPECT_EQ(Http("POST", "/v1/platforms/spherobolt/libraries:import", R"({"libraryJson": "{\"not\": 1}"})").status,
            400);
  EXPECT_EQ(Http("POST", "/v1/platforms/spherobolt/libraries:rebuild", R"({"mode": "exact"})").status, 400);
  EXPECT_EQ(Http("POST", "/v1/platforms/spherobolt/libraries/7:activate").status, 404);
  EXPECT_EQ(Http("POST", "/v1/platforms", R"({"description": {"name": "Bad Name!"}})").status, 400);
  EXPECT_EQ(Http("POST", "/v1/platforms", "{}", "").status, 401);

  EXPECT_EQ(snapshot(), before);
}

TEST_F(ApiTest, TelemetryRetriesAreIdempotent) {
  const v1::Behaviour sc4 = Behaviour("SC4");
  std::vector<v1::TelemetryWindow> windows = {Window(sc4, "flaky", 1), Window(sc4, "flaky", 2),
                                              Window(sc4, "flaky", 3)};
  v1::UploadSummary summary = Upload(windows);
  EXPECT_EQ(summary.accepted(), 3u);
  EXPECT_EQ(summary.last_acknowledged_sequence(), 3u);

  // The sender did not see that summary and sends everything again, with one new and one bad window.
  windows.push_back(Window(sc4, "flaky", 4));
  windows.push_back(Window(sc4, "flaky", 5));
  windows.back().mutable_frames(0)->clear_robots();
  windows.push_back(Window(sc4, "flaky", 6));
  summary = Upload(windows);
  EXPECT_EQ(summary.accepted(), 2u);
  EXPECT_EQ(summary.duplicates(), 3u);
  EXPECT_EQ(summary.rejected(), 1u);
  EXPECT_EQ(summary.last_acknowledged_sequence(), 6u);
  ASSERT_EQ(summary.acks_size(), 6);
  EXPECT_EQ(summary.acks(0).result(), v1::WindowAck::DUPLICATE);
  EXPECT_EQ(summary.acks(3).result(), v1::WindowAck::ACCEPTED);
  EXPECT_EQ(summary.acks(4).result(), v1::WindowAck::REJECTED);
  EXPECT_THAT(summary.acks(4).message(), HasSubstr("frames[0].robots has 0 entries"));
  EXPECT_EQ(summary.acks(5).sequence(), 6u);
  EXPECT_EQ(summary.acks(5).behaviour_id(), sc4.id());
  EXPECT_EQ(Behaviour("SC4").window_count(), 5u);
}

// A client that runs each proposal on a simulated Sphero swarm and answers with its window.
class SpheroInTheLoop {
 public:
  explicit SpheroInTheLoop(v1::TuningService::Stub& stub) : context_(Context()), stream_(stub.TuneLive(context_.get())) {
    swarm_.Reset(3);
  }

  bool Start(const v1::TuneLiveStart& start) {
    v1::TuneLiveClientMessage message;
    *message.mutable_start() = start;
    return stream_->Write(message);
  }

  // Runs proposals until the server's result (or the stream's end); `answer_step` may change the
  // step an answer claims.
  std::optional<v1::TuneLiveResult> Run(const std::function<std::uint32_t(std::uint32_t)>& answer_step = {}) {
    for (v1::TuneLiveServerMessage message; stream_->Read(&message);) {
      if (message.has_result()) return message.result();
      const v1::TuneLiveProposal& proposal = message.proposal();
      proposals_.push_back(proposal);
      Result<SwarmParams> params = ParamsFromProto(proposal.robot_params(), "robot_params");
      EXPECT_TRUE(params.ok());
      const int ticks = static_cast<int>(std::lround(proposal.run_seconds() / 0.25));
      v1::TuneLiveClientMessage answer;
      answer.mutable_observation()->set_step(answer_step ? answer_step(proposal.step()) : proposal.step());
      AddFrames(swarm_.Run(*params, ticks).frames, answer.mutable_observation()->mutable_frames());
      if (!stream_->Write(answer)) break;
    }
    return std::nullopt;
  }

  grpc::Status Finish() {
    stream_->WritesDone();
    return stream_->Finish();
  }

  const std::vector<v1::TuneLiveProposal>& proposals() const { return proposals_; }
  grpc::ClientReaderWriter<v1::TuneLiveClientMessage, v1::TuneLiveServerMessage>& stream() { return *stream_; }

 private:
  std::unique_ptr<grpc::ClientContext> context_;
  std::unique_ptr<grpc::ClientReaderWriter<v1::TuneLiveClientMessage, v1::TuneLiveServerMessage>> stream_;
  SpheroSwarm swarm_;
  std::vector<v1::TuneLiveProposal> proposals_;
};

TEST_F(ApiTest, TuneLiveTunesWithTheRobotsInTheLoop) {
  v1::TuneLiveStart start;
  start.set_platform(std::string(kSphero));
  *start.mutable_current_params() = Behaviour("SR2").params();
  {
    SpheroInTheLoop client(*tuning_);
    ASSERT_TRUE(client.Start(start));
    EXPECT_FALSE(client.Run().has_value());
    EXPECT_EQ(client.Finish().error_code(), grpc::StatusCode::FAILED_PRECONDITION);  // no active library version
  }
  SetUpLibrary();
  start.set_max_steps(6);
  start.set_target_reward(5.0);  // every row structured: the step limit ends the session unless a window is perfect
  {
    SpheroInTheLoop client(*tuning_);
    ASSERT_TRUE(client.Start(start));
    const std::optional<v1::TuneLiveResult> result = client.Run();
    ASSERT_TRUE(client.Finish().ok());
    ASSERT_TRUE(result.has_value());
    ASSERT_GT(result->steps(), 0u);
    EXPECT_EQ(result->converged(), result->reward_trace(static_cast<int>(result->steps()) - 1) >= 5.0);
    if (!result->converged()) {
      EXPECT_EQ(result->steps(), 6u);
    }
    EXPECT_EQ(result->reward_trace_size(), static_cast<int>(result->steps()));
    EXPECT_EQ(result->library_version(), 1);
    ASSERT_EQ(client.proposals().size(), result->steps());
    EXPECT_EQ(client.proposals()[0].step(), 1u);
    EXPECT_FALSE(client.proposals()[0].has_last_reward());
    if (result->steps() > 1) {
      EXPECT_DOUBLE_EQ(client.proposals()[1].last_reward(), result->reward_trace(0));
    }
    EXPECT_DOUBLE_EQ(client.proposals()[0].run_seconds(), 2.5);  // ten Sphero control ticks
    // The answer is the best-rewarded proposal.
    const auto best = std::max_element(result->reward_trace().begin(), result->reward_trace().end());
    const v1::TuneLiveProposal& best_proposal =
        client.proposals()[static_cast<size_t>(best - result->reward_trace().begin())];
    EXPECT_EQ(Json(best_proposal.robot_params()), Json(result->robot_params()));
    EXPECT_EQ(Json(best_proposal.boid_params()), Json(result->boid_params()));
  }
  start.set_target_reward(-5.0);  // any window converges
  {
    SpheroInTheLoop client(*tuning_);
    ASSERT_TRUE(client.Start(start));
    const std::optional<v1::TuneLiveResult> result = client.Run();
    ASSERT_TRUE(client.Finish().ok());
    ASSERT_TRUE(result.has_value());
    EXPECT_TRUE(result->converged());
    EXPECT_EQ(result->steps(), 1u);
  }
  {
    SpheroInTheLoop client(*tuning_);
    ASSERT_TRUE(client.Start(start));
    client.Run([](std::uint32_t step) { return step + 1; });
    const grpc::Status status = client.Finish();
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(status.error_message(), HasSubstr("observation.step is 2, but the open proposal is step 1"));
  }
  {
    SpheroInTheLoop client(*tuning_);
    ASSERT_TRUE(client.Start(start));
    v1::TuneLiveServerMessage proposal;
    ASSERT_TRUE(client.stream().Read(&proposal));
    EXPECT_EQ(client.Finish().error_code(), grpc::StatusCode::CANCELLED);  // half-closed before answering
  }
}

TEST_F(ApiTest, MetricsCountWhatHappened) {
  SetUpLibrary();
  v1::TuneResponse tuned;
  ASSERT_TRUE(tuning_->Tune(Context().get(), TuneOf("SR3"), &tuned).ok());
  Http("GET", "/v1/platforms/roomba");
  const TestHttpResponse metrics = Http("GET", "/metrics", "", "");
  ASSERT_EQ(metrics.status, 200);
  EXPECT_THAT(metrics.body, HasSubstr("comot_build_info{version=\"" COMOT_VERSION "\"} 1"));
  EXPECT_THAT(metrics.body, HasSubstr("comot_requests_total{code=\"OK\",method=\"comot.v1.TelemetryService/Upload\","
                                      "transport=\"grpc\"} 1"));
  EXPECT_THAT(metrics.body, HasSubstr("comot_requests_total{code=\"NOT_FOUND\",method=\"comot.v1.LibraryService/"
                                      "GetPlatform\",transport=\"http\"} 1"));
  EXPECT_THAT(metrics.body, HasSubstr(R"(comot_telemetry_windows_total{result="accepted"} 12)"));
  EXPECT_THAT(metrics.body, HasSubstr("comot_telemetry_frames_total 480"));
  EXPECT_THAT(metrics.body, HasSubstr("comot_tune_steps_count 1"));
  EXPECT_THAT(metrics.body, HasSubstr(R"(comot_library_version{platform="spherobolt"} 1)"));
  EXPECT_THAT(metrics.body, HasSubstr(R"(comot_library_behaviours{label="collective",platform="spherobolt"} 6)"));
  EXPECT_THAT(metrics.body, HasSubstr("# HELP comot_library_behaviours Behaviours the platform's active transfer "
                                      "library was built from, by label (random, collective)"));
  EXPECT_THAT(metrics.body, HasSubstr(R"(comot_jobs{state="running"} 0)"));
  EXPECT_EQ(Http("GET", "/readyz", "", "").status, 200);
}

// comot_library_behaviours is what its help says: the active library's counts. A window filed under a
// new collective behaviour changes what is stored, not the gauge, until a library is built with it.
TEST_F(ApiTest, TheLibraryBehaviourGaugeCountsTheActiveLibrary) {
  SetUpLibrary();
  v1::TelemetryWindow novel = Window(Behaviour("SC1"), "novel", 1);
  *novel.mutable_params() = Behaviour("SC1").params();
  novel.mutable_params()->set_ws(0.123456);
  novel.set_label(v1::LABEL_COLLECTIVE);
  v1::WindowAck ack;
  ASSERT_TRUE(telemetry_->UploadWindow(Context().get(), novel, &ack).ok());
  v1::GetPlatformRequest get;
  get.set_platform(std::string(kSphero));
  v1::Platform sphero;
  ASSERT_TRUE(library_->GetPlatform(Context().get(), get, &sphero).ok());
  EXPECT_EQ(sphero.behaviours().collective(), 7u);
  const std::string gauge = R"(comot_library_behaviours{label="collective",platform="spherobolt"} )";
  EXPECT_THAT(Http("GET", "/metrics", "", "").body, HasSubstr(gauge + "6\n"));
  Rebuild();
  EXPECT_THAT(Http("GET", "/metrics", "", "").body, HasSubstr(gauge + "7\n"));
}

// Issue 16: each of these forged documents became a library version, and tuning through the first
// changed Tune's answer. Now each is INVALID_ARGUMENT naming the field, on both front ends, and
// nothing is stored; the honest export still imports.
TEST_F(ApiTest, ForgedLibraryImportsAreRefusedNamingTheFieldAndStoreNothing) {
  SetUpLibrary();
  v1::ExportLibraryRequest export_request;
  export_request.set_platform(std::string(kSphero));
  v1::ExportLibraryResponse exported;
  ASSERT_TRUE(library_->ExportLibrary(Context().get(), export_request, &exported).ok());
  v1::TuneResponse before;
  ASSERT_TRUE(tuning_->Tune(Context().get(), TuneOf("SR1"), &before).ok());

  const std::vector<std::pair<std::function<void(nlohmann::json&)>, std::string>> forgeries = {
      {[](auto& j) { j["features_r2b"]["features"][3]["source_stats"]["mean"] = 1e308; },
       "library_json: features_r2b.features[3].source_stats.mean must be a finite number within ±3.40282e+38, got "
       "1e+308"},
      {[](auto& j) {
         nlohmann::json& stats = j["features_r2b"]["features"][0]["target_stats"];
         stats["min"] = stats["max"].get<double>() + 1;
       },
       "library_json: features_r2b.features[0].target_stats.min"},
      {[](auto& j) { j["bins"] = 0; }, "library_json: bins must be within [2, 4096], got 0"},
      {[](auto& j) { j["features_r2b"]["bins"] = 1'000'000'000; },
       "library_json: features_r2b.bins must be within [2, 4096], got 1000000000"},
      {[](auto& j) { j["smoothing"] = -1; }, "library_json: smoothing must be within (0, 1e+06], got -1"},
  };
  v1::ImportLibraryRequest request;
  request.set_platform(std::string(kSphero));
  request.set_activate(true);
  for (const auto& [forge, message] : forgeries) {
    SCOPED_TRACE(message);
    nlohmann::json forged = nlohmann::json::parse(exported.library_json());
    forge(forged);
    request.set_library_json(forged.dump());
    v1::LibraryVersion version;
    const grpc::Status status = library_->ImportLibrary(Context().get(), request, &version);
    EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
    EXPECT_THAT(status.error_message(), HasSubstr(message));
    ExpectSameAnswer(status, version, Http("POST", "/v1/platforms/spherobolt/libraries:import", Body(request)));
  }
  v1::ListLibraryVersionsRequest list;
  list.set_platform(std::string(kSphero));
  v1::ListLibraryVersionsResponse versions;
  ASSERT_TRUE(library_->ListLibraryVersions(Context().get(), list, &versions).ok());
  EXPECT_EQ(versions.versions_size(), 1);
  v1::TuneResponse after;
  ASSERT_TRUE(tuning_->Tune(Context().get(), TuneOf("SR1"), &after).ok());
  EXPECT_EQ(Without(Json(after), {"seconds"}), Without(Json(before), {"seconds"}));

  request.set_library_json(exported.library_json());
  v1::LibraryVersion imported;
  ASSERT_TRUE(library_->ImportLibrary(Context().get(), request, &imported).ok());
  EXPECT_EQ(imported.version(), 2);
}

// A window holds 1–4096 frames (types.proto, TelemetryWindow.frames): the longest is stored, one
// frame more is refused naming the limit, on both front ends.
TEST_F(ApiTest, AWindowHoldsAtMost4096FramesOnBothFrontEnds) {
  const v1::Behaviour sc1 = Behaviour("SC1");
  v1::TelemetryWindow longest = Window(sc1, "long", 1, 4096);
  v1::WindowAck ack;
  ASSERT_TRUE(telemetry_->UploadWindow(Context().get(), longest, &ack).ok());
  EXPECT_EQ(ack.result(), v1::WindowAck::ACCEPTED);
  longest.set_sequence(2);
  const TestHttpResponse http = Http("POST", "/v1/platforms/spherobolt/windows", Body(longest));
  ASSERT_EQ(http.status, 200) << http.body;
  EXPECT_EQ(nlohmann::json::parse(http.body)["result"], "ACCEPTED");

  const v1::TelemetryWindow too_long = Window(sc1, "long", 3, 4097);
  const grpc::Status status = telemetry_->UploadWindow(Context().get(), too_long, &ack);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(status.error_message(), "frames has 4097 frames, more than the 4096 a window may hold");
  ExpectSameAnswer(status, ack, Http("POST", "/v1/platforms/spherobolt/windows", Body(too_long)));
  EXPECT_EQ(Behaviour("SC1").window_count(), 2u);
}

// Sequences start at 1 (types.proto, TelemetryWindow.sequence): 0 is refused whichever way it comes,
// and nothing of the sender is stored.
TEST_F(ApiTest, SequenceZeroIsRefusedOnEveryPath) {
  const v1::TelemetryWindow zero = Window(Behaviour("SC1"), "zero", 0);
  v1::WindowAck ack;
  const grpc::Status status = telemetry_->UploadWindow(Context().get(), zero, &ack);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_THAT(status.error_message(), HasSubstr("sequence must be at least 1"));
  ExpectSameAnswer(status, ack, Http("POST", "/v1/platforms/spherobolt/windows", Body(zero)));
  const v1::UploadSummary summary = Upload({zero});
  ASSERT_EQ(summary.acks_size(), 1);
  EXPECT_EQ(summary.acks(0).result(), v1::WindowAck::REJECTED);
  EXPECT_EQ(summary.acks(0).message(), status.error_message());
  v1::GetSenderRequest sender_request;
  sender_request.set_gateway_id("zero");
  v1::Sender sender;
  ASSERT_TRUE(telemetry_->GetSender(Context().get(), sender_request, &sender).ok());
  EXPECT_EQ(sender.last_sequence(), 0u);
  EXPECT_EQ(Behaviour("SC1").window_count(), 0u);
}

// A new platform's length_unit is one of the contract's (types.proto): another is INVALID_ARGUMENT
// naming the field and the accepted units, and creates nothing.
TEST_F(ApiTest, ANewPlatformNamesALengthUnitTheContractKnows) {
  v1::GetPlatformRequest get;
  get.set_platform(std::string(kSphero));
  v1::Platform sphero;
  ASSERT_TRUE(library_->GetPlatform(Context().get(), get, &sphero).ok());
  v1::CreatePlatformRequest create;
  *create.mutable_description() = sphero.description();
  create.mutable_description()->set_name("rover");
  create.mutable_description()->set_length_unit("furlong");
  v1::Platform platform;
  const grpc::Status status = library_->CreatePlatform(Context().get(), create, &platform);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(status.error_message(), "description.length_unit 'furlong' must be one of m, cm, mm, boid");
  ExpectSameAnswer(status, platform, Http("POST", "/v1/platforms", Body(create)));
  get.set_platform("rover");
  EXPECT_EQ(library_->GetPlatform(Context().get(), get, &platform).error_code(), grpc::StatusCode::NOT_FOUND);

  create.mutable_description()->set_length_unit("mm");
  ASSERT_TRUE(library_->CreatePlatform(Context().get(), create, &platform).ok());
  EXPECT_EQ(platform.description().length_unit(), "mm");
}

// protobuf's JSON parser would read `"robots": [[r], [r], [r]]` as three robots; the HTTP front end
// refuses a list inside a repeated field's list, naming where, and stores nothing.
TEST_F(ApiTest, NestedJsonListsAreRefusedNamingTheField) {
  nlohmann::json window = nlohmann::json::parse(Body(Window(Behaviour("SC1"), "nested", 1)));
  nlohmann::json nested = nlohmann::json::array();
  for (const nlohmann::json& robot : window["frames"][2]["robots"]) nested.push_back(nlohmann::json::array({robot}));
  window["frames"][2]["robots"] = nested;
  TestHttpResponse http = Http("POST", "/v1/platforms/spherobolt/windows", window.dump());
  EXPECT_EQ(http.status, 400);
  EXPECT_EQ(nlohmann::json::parse(http.body)["message"],
            "frames[2].robots[0] is a list inside the list 'robots': a repeated field takes one flat list of its values");
  EXPECT_EQ(Behaviour("SC1").window_count(), 0u);

  nlohmann::json tune = nlohmann::json::parse(Body(TuneOf("SR1")));
  tune["recentFrames"] = nlohmann::json::array({window["frames"][0]["robots"]});
  http = Http("POST", "/v1/platforms/spherobolt:tune", tune.dump());
  EXPECT_EQ(http.status, 400);
  EXPECT_THAT(http.body, HasSubstr("recentFrames[0] is a list inside the list 'recent_frames'"));
}

// What this process writes to standard output while it lives: where an in-process comotd logs
// (spdlog's default logger, which lives in the spdlog library, out of a test's reach).
class CapturedStdout {
 public:
  explicit CapturedStdout(std::filesystem::path file) : file_(std::move(file)) {
    std::fflush(stdout);
    saved_ = ::dup(STDOUT_FILENO);
    const int fd = ::open(file_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    ::dup2(fd, STDOUT_FILENO);
    ::close(fd);
  }
  ~CapturedStdout() { Restore(); }

  // Ends the capture.
  std::string Text() {
    Restore();
    std::ifstream in(file_);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

 private:
  void Restore() {
    if (saved_ < 0) return;
    std::fflush(stdout);
    ::dup2(saved_, STDOUT_FILENO);
    ::close(saved_);
    saved_ = -1;
  }

  std::filesystem::path file_;
  int saved_ = -1;
};

// A failed login leaves one info line with the method and the caller's address and why it was refused
// — never the token that was sent, nor the server's.
TEST_F(ApiTest, RefusedCallsAreLoggedAtInfoWithTheCallerButNeverTheToken) {
  const std::string forged = "forged-token-0123";
  CapturedStdout log(dir_.path() / "log.txt");
  v1::Platform platform;
  EXPECT_EQ(library_->CreatePlatform(Context(forged).get(), {}, &platform).error_code(),
            grpc::StatusCode::UNAUTHENTICATED);
  EXPECT_EQ(Http("POST", "/v1/platforms", "{}", forged).status, 401);
  EXPECT_EQ(Http("GET", "/v1/platforms", "", "").status, 401);
  v1::ListPlatformsResponse listed;
  EXPECT_TRUE(library_->ListPlatforms(Context().get(), {}, &listed).ok());  // the right token: nothing logged
  const std::string text = log.Text();
  const auto refused = [](const std::string& rest) { return ::testing::ContainsRegex("info[^\n]*\\] refused " + rest); };
  EXPECT_THAT(text, refused("[^\n]* from ipv4:127\\.0\\.0\\.1:[0-9]+: invalid bearer token"));
  EXPECT_THAT(text, refused("comot\\.v1\\.LibraryService/CreatePlatform from [^\n]*: invalid bearer token"));
  EXPECT_THAT(text, refused("comot\\.v1\\.LibraryService/ListPlatforms from [^\n]*: this server needs a bearer token"));
  EXPECT_THAT(text, ::testing::Not(HasSubstr(forged)));
  EXPECT_THAT(text, ::testing::Not(HasSubstr(kToken)));
  size_t refusals = 0;
  for (size_t at = text.find("] refused "); at != std::string::npos; at = text.find("] refused ", at + 1)) ++refusals;
  EXPECT_EQ(refusals, 3u) << text;
}

}  // namespace
}  // namespace comot::server::testing
