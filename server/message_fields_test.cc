// Filling request fields from URL text (path parameters and query strings) by name.
#include "server/message_fields.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <google/protobuf/struct.pb.h>

#include "comot/v1/library.pb.h"
#include "comot/v1/telemetry.pb.h"
#include "comot/v1/tuning.pb.h"

namespace comot::server {
namespace {

TEST(MessageFieldsTest, SetsScalarsEnumsAndNestedFields) {
  v1::ListBehavioursRequest list;
  ASSERT_TRUE(SetFieldFromText(&list, "platform", "pioneer3dx").ok());
  ASSERT_TRUE(SetFieldFromText(&list, "pageSize", "25").ok());  // JSON name
  ASSERT_TRUE(SetFieldFromText(&list, "label", "LABEL_RANDOM").ok());
  EXPECT_EQ(list.platform(), "pioneer3dx");
  EXPECT_EQ(list.page_size(), 25u);
  EXPECT_EQ(list.label(), v1::LABEL_RANDOM);
  ASSERT_TRUE(SetFieldFromText(&list, "label", "2").ok());
  EXPECT_EQ(list.label(), v1::LABEL_COLLECTIVE);

  v1::GetLibraryVersionRequest get;
  ASSERT_TRUE(SetFieldFromText(&get, "version", "-3").ok());
  ASSERT_TRUE(SetFieldFromText(&get, "include_library_json", "true").ok());
  EXPECT_TRUE(get.has_version());
  EXPECT_EQ(get.version(), -3);
  EXPECT_TRUE(get.include_library_json());

  v1::TuneRequest tune;
  ASSERT_TRUE(SetFieldFromText(&tune, "current_params.ws", "0.25").ok());
  ASSERT_TRUE(SetFieldFromText(&tune, "current_params.vmax", "Infinity").ok());
  EXPECT_EQ(SetFieldFromText(&tune, "recent_frames", "x").error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(tune.current_params().ws(), 0.25);
  EXPECT_TRUE(std::isinf(tune.current_params().vmax()));
}

TEST(MessageFieldsTest, RejectsWhatTextCannotSetNamingTheField) {
  v1::ListBehavioursRequest list;
  grpc::Status status = SetFieldFromText(&list, "page_size", "-1");
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(status.error_message().find("page_size"), std::string::npos) << status.error_message();
  status = SetFieldFromText(&list, "page_size", "12abc");
  EXPECT_EQ(status.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  status = SetFieldFromText(&list, "label", "LABEL_PURPLE");
  EXPECT_NE(status.error_message().find("comot.v1.Label"), std::string::npos) << status.error_message();
  status = SetFieldFromText(&list, "colour", "red");
  EXPECT_NE(status.error_message().find("'colour' is not a field of comot.v1.ListBehavioursRequest"),
            std::string::npos)
      << status.error_message();

  v1::GetLibraryVersionRequest get;
  status = SetFieldFromText(&get, "include_library_json", "yes");
  EXPECT_NE(status.error_message().find("true or false"), std::string::npos) << status.error_message();

  v1::TuneRequest tune;
  EXPECT_FALSE(SetFieldFromText(&tune, "current_params", "1").ok());  // a message, not a scalar
  EXPECT_EQ(FindTextSettableField(v1::TuneRequest::descriptor(), "current_params"), nullptr);
  EXPECT_NE(FindTextSettableField(v1::TuneRequest::descriptor(), "current_params.pa"), nullptr);
}

// protobuf's JSON parser (3.21) reads `"robots": [[r], [r], [r]]` as three robots; the check refuses
// every list inside a repeated field's list, naming where, and leaves all else to the parser.
TEST(MessageFieldsTest, NestedListsInARepeatedFieldAreRefusedNamingTheField) {
  const google::protobuf::Descriptor* window = v1::TelemetryWindow::descriptor();
  const grpc::Status nested = CheckNoNestedLists(
      window, R"({"gatewayId": "g", "frames": [{"robots": [{"x": 1}, {"x": 2}]}, {"robots": [[{"x": 1}], [{"x": 2}]]}]})");
  EXPECT_EQ(nested.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_EQ(nested.error_message(),
            "frames[1].robots[0] is a list inside the list 'robots': a repeated field takes one flat list of its values");
  const std::string frames = CheckNoNestedLists(window, R"({"frames": [[{"seconds": 1}]]})").error_message();
  EXPECT_TRUE(frames.starts_with("frames[0] is a list inside the list 'frames'")) << frames;
  const std::string rewards =
      CheckNoNestedLists(v1::TuneResponse::descriptor(), R"({"rewardTrace": [1, [2, 3]]})").error_message();
  EXPECT_TRUE(rewards.starts_with("rewardTrace[1] is a list inside the list 'reward_trace'")) << rewards;

  EXPECT_TRUE(CheckNoNestedLists(window, R"({"frames": [{"robots": [{"x": 1}, {"x": 2}]}, {"robots": []}]})").ok());
  // Whatever is not a nested list is the parser's to judge: lists where no list belongs, unknown
  // fields, malformed JSON.
  EXPECT_TRUE(CheckNoNestedLists(window, R"({"frames": [{"seconds": [[1]]}], "unknown": [[1]]})").ok());
  EXPECT_TRUE(CheckNoNestedLists(window, R"({"frames": [{"robots": [})").ok());
  // A well-known type's own JSON may hold lists of lists.
  EXPECT_TRUE(CheckNoNestedLists(google::protobuf::Struct::descriptor(), R"({"matrix": [[1, 2], [3, 4]]})").ok());
}

}  // namespace
}  // namespace comot::server
