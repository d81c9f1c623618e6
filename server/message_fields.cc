#include "server/message_fields.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <string>

namespace comot::server {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using google::protobuf::Message;
using google::protobuf::Reflection;

const FieldDescriptor* FindByName(const Descriptor* type, std::string_view name) {
  const std::string key(name);
  const FieldDescriptor* field = type->FindFieldByName(key);
  return field != nullptr ? field : type->FindFieldByCamelcaseName(key);
}

bool IsTextScalar(const FieldDescriptor* field) {
  return field->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE && field->type() != FieldDescriptor::TYPE_BYTES;
}

// Walks the dotted prefix of `path`, creating intermediate messages when `message` is non-null.
// Returns the final field, or nullptr when the path does not end in a text-settable field.
const FieldDescriptor* Resolve(const Descriptor* type, std::string_view path, Message** message) {
  while (true) {
    const size_t dot = path.find('.');
    const FieldDescriptor* field = FindByName(type, path.substr(0, dot));
    if (field == nullptr) return nullptr;
    if (dot == std::string_view::npos) return IsTextScalar(field) ? field : nullptr;
    if (field->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE || field->is_repeated()) return nullptr;
    if (message != nullptr) *message = (*message)->GetReflection()->MutableMessage(*message, field);
    type = field->message_type();
    path.remove_prefix(dot + 1);
  }
}

template <typename T>
bool ParseInteger(std::string_view text, T* value) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return error == std::errc() && end == text.data() + text.size();
}

// JSON spells the non-finite values NaN, Infinity and -Infinity; from_chars knows them too.
bool ParseDouble(std::string_view text, double* value) {
  if (text == "Infinity" || text == "-Infinity") {
    *value = (text.front() == '-' ? -1 : 1) * std::numeric_limits<double>::infinity();
    return true;
  }
  if (text == "NaN") {
    *value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  return ParseInteger(text, value);
}

grpc::Status BadValue(const FieldDescriptor* field, std::string_view text, std::string_view expected) {
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "field '" + field->name() + "': '" +
                                                              std::string(text) + "' is not " +
                                                              std::string(expected));
}

}  // namespace

const FieldDescriptor* FindTextSettableField(const Descriptor* type, std::string_view path) {
  return Resolve(type, path, nullptr);
}

grpc::Status SetFieldFromText(Message* message, std::string_view path, std::string_view text) {
  Message* target = message;
  const FieldDescriptor* field = Resolve(message->GetDescriptor(), path, &target);
  if (field == nullptr) {
    return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                        "'" + std::string(path) + "' is not a field of " + message->GetDescriptor()->full_name() +
                            " that a URL can set");
  }
  const Reflection* reflection = target->GetReflection();
  const bool repeated = field->is_repeated();
  switch (field->cpp_type()) {
    case FieldDescriptor::CPPTYPE_INT32: {
      int32_t v = 0;
      if (!ParseInteger(text, &v)) return BadValue(field, text, "a 32-bit integer");
      repeated ? reflection->AddInt32(target, field, v) : reflection->SetInt32(target, field, v);
      break;
    }
    case FieldDescriptor::CPPTYPE_INT64: {
      int64_t v = 0;
      if (!ParseInteger(text, &v)) return BadValue(field, text, "a 64-bit integer");
      repeated ? reflection->AddInt64(target, field, v) : reflection->SetInt64(target, field, v);
      break;
    }
    case FieldDescriptor::CPPTYPE_UINT32: {
      uint32_t v = 0;
      if (!ParseInteger(text, &v)) return BadValue(field, text, "an unsigned 32-bit integer");
      repeated ? reflection->AddUInt32(target, field, v) : reflection->SetUInt32(target, field, v);
      break;
    }
    case FieldDescriptor::CPPTYPE_UINT64: {
      uint64_t v = 0;
      if (!ParseInteger(text, &v)) return BadValue(field, text, "an unsigned 64-bit integer");
      repeated ? reflection->AddUInt64(target, field, v) : reflection->SetUInt64(target, field, v);
      break;
    }
    case FieldDescriptor::CPPTYPE_DOUBLE:
    case FieldDescriptor::CPPTYPE_FLOAT: {
      double v = 0;
      if (!ParseDouble(text, &v)) return BadValue(field, text, "a number");
      if (field->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE) {
        repeated ? reflection->AddDouble(target, field, v) : reflection->SetDouble(target, field, v);
      } else {
        const auto f = static_cast<float>(v);
        repeated ? reflection->AddFloat(target, field, f) : reflection->SetFloat(target, field, f);
      }
      break;
    }
    case FieldDescriptor::CPPTYPE_BOOL: {
      if (text != "true" && text != "false") return BadValue(field, text, "true or false");
      repeated ? reflection->AddBool(target, field, text == "true")
               : reflection->SetBool(target, field, text == "true");
      break;
    }
    case FieldDescriptor::CPPTYPE_ENUM: {
      const google::protobuf::EnumDescriptor* type = field->enum_type();
      const google::protobuf::EnumValueDescriptor* value = type->FindValueByName(std::string(text));
      int number = 0;
      if (value == nullptr && ParseInteger(text, &number)) value = type->FindValueByNumber(number);
      if (value == nullptr) return BadValue(field, text, "a value of " + type->full_name());
      repeated ? reflection->AddEnum(target, field, value) : reflection->SetEnum(target, field, value);
      break;
    }
    case FieldDescriptor::CPPTYPE_STRING: {
      repeated ? reflection->AddString(target, field, std::string(text))
               : reflection->SetString(target, field, std::string(text));
      break;
    }
    case FieldDescriptor::CPPTYPE_MESSAGE:
      break;  // excluded by Resolve
  }
  return grpc::Status::OK;
}

}  // namespace comot::server
