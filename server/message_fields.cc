#include "server/message_fields.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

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

// google.protobuf.Value, ListValue and their kin have JSON forms of their own, lists of lists among
// them; their insides are not fields to check.
bool IsWellKnown(const Descriptor* type) { return type->file()->package() == "google.protobuf"; }

// A SAX handler (nlohmann::json::sax_parse) that walks a JSON body alongside the message types its
// objects stand for, and stops at the first list inside the list of a repeated field. Each open
// object knows the message type its keys name (none for a well-known type, or under a key that names
// no field — the parser refuses that itself), or the value field when it is a map, and the field its
// current key names; each open list knows the repeated field it fills (none when it fills no checked
// field) and its current element.
class NestedListFinder {
 public:
  using Json = nlohmann::json;

  explicit NestedListFinder(const Descriptor* type) : type_(type) {}

  // Where the first nested list is, and in which field; empty when there is none.
  const std::string& found() const { return found_; }

  bool null() { return Value(); }
  bool boolean(bool) { return Value(); }
  bool number_integer(Json::number_integer_t) { return Value(); }
  bool number_unsigned(Json::number_unsigned_t) { return Value(); }
  bool number_float(Json::number_float_t, const Json::string_t&) { return Value(); }
  bool string(Json::string_t&) { return Value(); }
  bool binary(Json::binary_t&) { return Value(); }

  bool start_object(std::size_t) {
    Level object;
    if (levels_.empty()) {
      object.type = type_;
    } else if (const FieldDescriptor* field = levels_.back().field; field != nullptr) {
      if (field->is_map()) {
        object.map_value = field->message_type()->map_value();
      } else {
        object.type = CheckedMessageType(field);
      }
    }
    levels_.push_back(std::move(object));
    return true;
  }

  bool key(Json::string_t& name) {
    Level& object = levels_.back();
    object.key = name;
    object.field = object.map_value != nullptr ? object.map_value
                   : object.type != nullptr    ? FindByName(object.type, name)
                                               : nullptr;
    return true;
  }

  bool end_object() { return End(); }

  bool start_array(std::size_t) {
    const FieldDescriptor* field = levels_.empty() ? nullptr : levels_.back().field;
    if (field != nullptr && levels_.back().is_list) {
      found_ = Where() + " is a list inside the list '" + field->name() +
               "': a repeated field takes one flat list of its values";
      return false;
    }
    Level list;
    list.is_list = true;
    const bool message = field != nullptr && field->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE;
    const bool checked = field != nullptr && field->is_repeated() && !field->is_map() &&
                         (!message || CheckedMessageType(field) != nullptr);
    if (checked) list.field = field;
    levels_.push_back(std::move(list));
    return true;
  }

  bool end_array() { return End(); }

  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) { return false; }

 private:
  struct Level {
    bool is_list = false;
    const Descriptor* type = nullptr;          // an object's message type
    const FieldDescriptor* map_value = nullptr;  // an object that is a map: the field of its values
    const FieldDescriptor* field = nullptr;    // what the current key names, or the field a list fills
    std::string key;                           // an object's current key
    size_t index = 0;                          // a list's current element
  };

  // The message type whose fields the keys of a `field` object name; none for a scalar or a
  // well-known type.
  static const Descriptor* CheckedMessageType(const FieldDescriptor* field) {
    if (field->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE || IsWellKnown(field->message_type())) return nullptr;
    return field->message_type();
  }

  bool Value() {
    if (!levels_.empty() && levels_.back().is_list) ++levels_.back().index;
    return true;
  }

  bool End() {
    levels_.pop_back();
    return Value();
  }

  // The path of the value about to start: "frames[0].robots[1]".
  std::string Where() const {
    std::string path;
    for (const Level& level : levels_) {
      if (level.is_list) {
        path += "[" + std::to_string(level.index) + "]";
      } else {
        path += (path.empty() ? "" : ".") + level.key;
      }
    }
    return path;
  }

  const Descriptor* type_;
  std::vector<Level> levels_;
  std::string found_;
};

}  // namespace

grpc::Status CheckNoNestedLists(const Descriptor* type, std::string_view json) {
  NestedListFinder finder(type);
  nlohmann::json::sax_parse(json.begin(), json.end(), &finder);
  if (finder.found().empty()) return grpc::Status::OK;
  return grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, finder.found());
}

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
