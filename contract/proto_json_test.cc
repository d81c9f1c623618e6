// The JSON mapping of every comot.v1 message: each round-trips through ToJson/FromJson unchanged,
// field names come out in lowerCamelCase, and the mistakes clients make are reported.
#include "contract/proto_json.h"

#include <gtest/gtest.h>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/util/message_differencer.h>

#include "comot/v1/gateway.pb.h"
#include "comot/v1/jobs.pb.h"
#include "comot/v1/library.pb.h"
#include "comot/v1/telemetry.pb.h"
#include "comot/v1/tuning.pb.h"
#include "comot/v1/types.pb.h"

namespace comot::contract {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

// One message of each comot.v1 file; naming it also links the file's generated code in.
std::vector<const google::protobuf::FileDescriptor*> ProtoFiles() {
  return {v1::SwarmParams::descriptor()->file(),    v1::UploadSummary::descriptor()->file(),
          v1::TuneRequest::descriptor()->file(),    v1::LibraryVersion::descriptor()->file(),
          v1::Job::descriptor()->file(),            v1::GatewayMessage::descriptor()->file()};
}

// Sets every field of `message` (the last member of each oneof wins), recursing into messages
// down to `depth`; repeated fields get two elements. Values are exact in binary and in JSON, and
// Timestamps valid.
void Fill(Message* message, int depth) {
  const Descriptor* type = message->GetDescriptor();
  const google::protobuf::Reflection* r = message->GetReflection();
  if (type->full_name() == "google.protobuf.Timestamp") {  // JSON only knows years 1–9999
    r->SetInt64(message, type->FindFieldByName("seconds"), 1'700'000'000);
    r->SetInt32(message, type->FindFieldByName("nanos"), 250'000'000);
    return;
  }
  for (int i = 0; i < type->field_count(); ++i) {
    const FieldDescriptor* f = type->field(i);
    const int copies = f->is_repeated() ? 2 : 1;
    for (int k = 0; k < copies; ++k) {
      const int n = i + k + 1;
      switch (f->cpp_type()) {
        case FieldDescriptor::CPPTYPE_INT32: f->is_repeated() ? r->AddInt32(message, f, -n) : r->SetInt32(message, f, -n); break;
        case FieldDescriptor::CPPTYPE_INT64: f->is_repeated() ? r->AddInt64(message, f, 1'000'000'000'000 + n) : r->SetInt64(message, f, 1'000'000'000'000 + n); break;
        case FieldDescriptor::CPPTYPE_UINT32: f->is_repeated() ? r->AddUInt32(message, f, static_cast<uint32_t>(n)) : r->SetUInt32(message, f, static_cast<uint32_t>(n)); break;
        case FieldDescriptor::CPPTYPE_UINT64: f->is_repeated() ? r->AddUInt64(message, f, 1ULL << 60) : r->SetUInt64(message, f, 1ULL << 60); break;
        case FieldDescriptor::CPPTYPE_DOUBLE: f->is_repeated() ? r->AddDouble(message, f, n + 0.25) : r->SetDouble(message, f, n + 0.25); break;
        case FieldDescriptor::CPPTYPE_FLOAT: f->is_repeated() ? r->AddFloat(message, f, 0.5f) : r->SetFloat(message, f, 0.5f); break;
        case FieldDescriptor::CPPTYPE_BOOL: f->is_repeated() ? r->AddBool(message, f, true) : r->SetBool(message, f, true); break;
        case FieldDescriptor::CPPTYPE_ENUM: {
          const auto* value = f->enum_type()->value(f->enum_type()->value_count() - 1);
          f->is_repeated() ? r->AddEnum(message, f, value) : r->SetEnum(message, f, value);
          break;
        }
        case FieldDescriptor::CPPTYPE_STRING: {
          const std::string text = "text " + std::to_string(n) + " ✓";
          f->is_repeated() ? r->AddString(message, f, text) : r->SetString(message, f, text);
          break;
        }
        case FieldDescriptor::CPPTYPE_MESSAGE:
          if (depth > 0) Fill(f->is_repeated() ? r->AddMessage(message, f) : r->MutableMessage(message, f), depth - 1);
          break;
      }
    }
  }
}

TEST(ProtoJsonTest, EveryMessageRoundTrips) {
  int messages = 0;
  const std::vector<const google::protobuf::FileDescriptor*> files = ProtoFiles();
  ASSERT_EQ(files.size(), 6u);
  for (const google::protobuf::FileDescriptor* file : files) {
    std::vector<const Descriptor*> types;
    for (int i = 0; i < file->message_type_count(); ++i) types.push_back(file->message_type(i));
    for (const Descriptor* type : types) {
      SCOPED_TRACE(type->full_name());
      const Message* prototype = google::protobuf::MessageFactory::generated_factory()->GetPrototype(type);
      std::unique_ptr<Message> original(prototype->New());
      Fill(original.get(), 3);
      std::string json;
      ASSERT_TRUE(ToJson(*original, &json).ok());
      std::unique_ptr<Message> parsed(prototype->New());
      const grpc::Status status = FromJson(json, parsed.get());
      ASSERT_TRUE(status.ok()) << status.error_message() << "\n" << json;
      EXPECT_TRUE(google::protobuf::util::MessageDifferencer::Equals(*original, *parsed)) << json;
      ++messages;
    }
  }
  EXPECT_GE(messages, 50);
}

TEST(ProtoJsonTest, FieldNamesAreLowerCamelCaseAndEnumsNames) {
  v1::TelemetryWindow window;
  window.set_gateway_id("lab-1");
  window.set_sequence(7);
  window.set_behaviour_id(42);
  window.set_label(v1::LABEL_COLLECTIVE);
  v1::RobotState* robot = window.add_frames()->add_robots();
  robot->set_x(1.5);
  std::string json;
  ASSERT_TRUE(ToJson(window, &json).ok());
  EXPECT_NE(json.find(R"("gatewayId":"lab-1")"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("sequence":"7")"), std::string::npos) << json;  // 64-bit integers are strings
  EXPECT_NE(json.find(R"("behaviourId":"42")"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("label":"LABEL_COLLECTIVE")"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("robots":[{"x":1.5,"y":0,"vx":0,"vy":0,"heading":0}])"), std::string::npos) << json;

  v1::Job job;
  job.set_state(v1::Job::RUNNING);
  job.mutable_created_at()->set_seconds(1'700'000'000);
  ASSERT_TRUE(ToJson(job, &json).ok());
  EXPECT_NE(json.find(R"("state":"RUNNING")"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("createdAt":"2023-11-14T22:13:20Z")"), std::string::npos) << json;
  EXPECT_NE(json.find(R"("progress":0)"), std::string::npos) << json;  // zeros are printed
}

TEST(ProtoJsonTest, SwarmParamsKeepPresence) {
  v1::SwarmParams params;
  params.set_ws(0.0);
  std::string json;
  ASSERT_TRUE(ToJson(params, &json).ok());
  EXPECT_EQ(json, R"({"ws":0})");  // a zero that was set is printed; unset parameters are absent

  v1::SwarmParams parsed;
  ASSERT_TRUE(FromJson(R"({"vmax": 1.0, "pa": 0})", &parsed).ok());
  EXPECT_TRUE(parsed.has_pa());
  EXPECT_FALSE(parsed.has_ws());
}

TEST(ProtoJsonTest, ParserNamesTheProblem) {
  v1::GetPlatformRequest request;
  grpc::Status status = FromJson(R"({"platfrom": "x"})", &request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("platfrom"), std::string::npos) << status.error_message();
  EXPECT_NE(status.error_message().find("comot.v1.GetPlatformRequest"), std::string::npos);

  status = FromJson(R"({"platform": )", &request);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("malformed JSON"), std::string::npos) << status.error_message();

  v1::ListBehavioursRequest list;
  status = FromJson(R"({"label": "LABEL_PURPLE"})", &list);
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("LABEL_PURPLE"), std::string::npos) << status.error_message();
}

TEST(ProtoJsonTest, AcceptsProtoFieldNamesToo) {
  v1::GetLibraryVersionRequest request;
  ASSERT_TRUE(FromJson(R"({"platform": "p", "include_library_json": true, "version": 3})", &request).ok());
  EXPECT_TRUE(request.include_library_json());
  EXPECT_EQ(request.version(), 3);
}

}  // namespace
}  // namespace comot::contract
