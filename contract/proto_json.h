// The JSON form of comot.v1 messages: the standard protobuf JSON mapping, with one set of options
// used by the HTTP front end, by tests comparing it with gRPC, and by clients printing `--json`.
// Because both front ends go through the same messages and these options, their answers cannot
// disagree.
#pragma once

#include <string>
#include <string_view>

#include <google/protobuf/message.h>
#include <grpcpp/support/status.h>

namespace comot::contract {

// lowerCamelCase names, enums by name, and fields without presence printed even when zero (so a
// client sees `"accepted": "0"` rather than nothing); compact. Fails (INTERNAL) only for values the
// mapping cannot express, such as a Timestamp outside years 1–9999.
grpc::Status ToJson(const google::protobuf::Message& message, std::string* json);

// Parses `json` into `message` (which is cleared first). Unknown fields are an error, so a
// misspelt field is reported rather than ignored. On failure the status is INVALID_ARGUMENT with
// the parser's account of the problem.
grpc::Status FromJson(std::string_view json, google::protobuf::Message* message);

}  // namespace comot::contract
