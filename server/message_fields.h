// Request text into protobuf messages through reflection, so one HTTP route binding serves every
// request message: fields set from the text of a URL (path parameters and query strings) by name,
// and the one shape check the JSON body needs before the protobuf JSON parser reads it.
#pragma once

#include <string_view>

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>
#include <grpcpp/support/status.h>

namespace comot::server {

// Resolves `path` — a field name ("platform"; the JSON name "pageSize" works too) or a dotted path
// into singular message fields ("current_params.ws") — to a field that text can set: a number,
// bool, enum or string, singular or repeated. nullptr otherwise.
const google::protobuf::FieldDescriptor* FindTextSettableField(const google::protobuf::Descriptor* type,
                                                              std::string_view path);

// Sets the field at `path` from `text`: integers in decimal, floating point as in JSON (including
// "NaN" and "Infinity"), bools as "true"/"false", enums by name or number, strings verbatim. A
// repeated field gets the value appended. INVALID_ARGUMENT naming the field when the path or the
// value is not acceptable.
grpc::Status SetFieldFromText(google::protobuf::Message* message, std::string_view path, std::string_view text);

// INVALID_ARGUMENT when the JSON body `json` of a `type` request holds a list inside the list of a
// repeated field ("frames[0].robots[1] is a list inside the list robots, …"). protobuf's JSON parser
// (3.21) flattens such lists silently, so `"robots": [[r], [r], [r]]` would read as three robots.
// Everything else — malformed JSON included — is left to that parser, which says what is wrong.
grpc::Status CheckNoNestedLists(const google::protobuf::Descriptor* type, std::string_view json);

}  // namespace comot::server
