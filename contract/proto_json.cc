#include "contract/proto_json.h"

#include <google/protobuf/util/json_util.h>

namespace comot::contract {

grpc::Status ToJson(const google::protobuf::Message& message, std::string* json) {
  google::protobuf::util::JsonPrintOptions options;
  options.always_print_primitive_fields = true;
  json->clear();
  const auto status = google::protobuf::util::MessageToJsonString(message, json, options);
  if (!status.ok()) {
    return grpc::Status(grpc::StatusCode::INTERNAL, "cannot print " +
                                                        message.GetDescriptor()->full_name() +
                                                        " as JSON: " + std::string(status.message()));
  }
  return grpc::Status::OK;
}

grpc::Status FromJson(std::string_view json, google::protobuf::Message* message) {
  message->Clear();
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(
      google::protobuf::StringPiece(json.data(), json.size()), message, options);
  if (!status.ok()) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "malformed JSON for " + message->GetDescriptor()->full_name() + ": " +
                            std::string(status.message()));
  }
  return grpc::Status::OK;
}

}  // namespace comot::contract
