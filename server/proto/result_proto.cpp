#include "server/proto/result_proto.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "flatcut.pb.h"

namespace flatcut::proto {

namespace {

using google::protobuf::FieldDescriptor;
using google::protobuf::Message;

[[noreturn]] void refuse(const std::string& path, const std::string& why) {
  throw std::runtime_error("the result document does not fit flatcut.v1.Result: " + path + " " + why);
}

template <typename Int>
Int whole_number(const nlohmann::json& value, const std::string& path) {
  if (value.is_number_unsigned() && std::in_range<Int>(value.get<std::uint64_t>())) return static_cast<Int>(value.get<std::uint64_t>());
  if (value.is_number_integer() && !value.is_number_unsigned() && std::in_range<Int>(value.get<std::int64_t>())) {
    return static_cast<Int>(value.get<std::int64_t>());
  }
  refuse(path, "is not a whole number that fits its field");
}

double real_number(const nlohmann::json& value, const std::string& path) {
  // The JSON text writes a non-finite number as null, which the field cannot hold either.
  if (!value.is_number() || !std::isfinite(value.get<double>())) refuse(path, "is not a finite number");
  return value.get<double>();
}

void fill(const nlohmann::json& object, Message& message, const std::string& path);

void add(const nlohmann::json& value, Message& message, const FieldDescriptor& field, const std::string& path) {
  const auto* r = message.GetReflection();
  switch (field.cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE: r->AddDouble(&message, &field, real_number(value, path)); break;
    case FieldDescriptor::CPPTYPE_FLOAT: r->AddFloat(&message, &field, static_cast<float>(real_number(value, path))); break;
    case FieldDescriptor::CPPTYPE_INT32: r->AddInt32(&message, &field, whole_number<std::int32_t>(value, path)); break;
    case FieldDescriptor::CPPTYPE_INT64: r->AddInt64(&message, &field, whole_number<std::int64_t>(value, path)); break;
    case FieldDescriptor::CPPTYPE_UINT32: r->AddUInt32(&message, &field, whole_number<std::uint32_t>(value, path)); break;
    case FieldDescriptor::CPPTYPE_UINT64: r->AddUInt64(&message, &field, whole_number<std::uint64_t>(value, path)); break;
    case FieldDescriptor::CPPTYPE_BOOL:
      if (!value.is_boolean()) refuse(path, "is not true or false");
      r->AddBool(&message, &field, value.get<bool>());
      break;
    case FieldDescriptor::CPPTYPE_STRING:
      if (!value.is_string()) refuse(path, "is not a string");
      r->AddString(&message, &field, value.get<std::string>());
      break;
    case FieldDescriptor::CPPTYPE_MESSAGE: fill(value, *r->AddMessage(&message, &field), path); break;
    default: refuse(path, "has a type the result schema does not use");
  }
}

void set(const nlohmann::json& value, Message& message, const FieldDescriptor& field, const std::string& path) {
  const auto* r = message.GetReflection();
  switch (field.cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE: r->SetDouble(&message, &field, real_number(value, path)); break;
    case FieldDescriptor::CPPTYPE_FLOAT: r->SetFloat(&message, &field, static_cast<float>(real_number(value, path))); break;
    case FieldDescriptor::CPPTYPE_INT32: r->SetInt32(&message, &field, whole_number<std::int32_t>(value, path)); break;
    case FieldDescriptor::CPPTYPE_INT64: r->SetInt64(&message, &field, whole_number<std::int64_t>(value, path)); break;
    case FieldDescriptor::CPPTYPE_UINT32: r->SetUInt32(&message, &field, whole_number<std::uint32_t>(value, path)); break;
    case FieldDescriptor::CPPTYPE_UINT64: r->SetUInt64(&message, &field, whole_number<std::uint64_t>(value, path)); break;
    case FieldDescriptor::CPPTYPE_BOOL:
      if (!value.is_boolean()) refuse(path, "is not true or false");
      r->SetBool(&message, &field, value.get<bool>());
      break;
    case FieldDescriptor::CPPTYPE_STRING:
      if (!value.is_string()) refuse(path, "is not a string");
      r->SetString(&message, &field, value.get<std::string>());
      break;
    case FieldDescriptor::CPPTYPE_MESSAGE: fill(value, *r->MutableMessage(&message, &field), path); break;
    default: refuse(path, "has a type the result schema does not use");
  }
}

void fill(const nlohmann::json& object, Message& message, const std::string& path) {
  if (!object.is_object()) refuse(path, "is not an object");
  const auto* descriptor = message.GetDescriptor();
  for (const auto& [key, value] : object.items()) {
    const std::string member = path.empty() ? key : path + "." + key;
    const FieldDescriptor* field = descriptor->FindFieldByName(key);
    if (!field) refuse(member, "is not a field of " + descriptor->full_name());
    if (value.is_null()) continue;  // as in protobuf's JSON mapping: the field stays unset
    if (!field->is_repeated()) {
      set(value, message, *field, member);
      continue;
    }
    if (!value.is_array()) refuse(member, "is not an array");
    for (const auto& element : value) {
      // Pairs and triples ([[a, b], ...]) go into a repeated number field row after row.
      if (element.is_array() && field->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) {
        for (const auto& number : element) add(number, message, *field, member);
      } else {
        add(element, message, *field, member);
      }
    }
  }
}

}  // namespace

std::string encode_result(const nlohmann::json& document) {
  flatcut::v1::Result result;
  fill(document, result, "");
  return result.SerializeAsString();
}

}  // namespace flatcut::proto
