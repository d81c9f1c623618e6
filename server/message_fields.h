// Setting protobuf fields from the text of a URL — path parameters and query strings — by field
// name, through reflection, so one HTTP route binding serves every request message.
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

}  // namespace comot::server
