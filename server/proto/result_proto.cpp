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

// Sets a singular field, or appends to a repeated one, from one JSON value of the field's type.
void put(const nlohmann::json& value, Message& message, const FieldDescriptor& field, const std::string& path) {
  const auto* r = message.GetReflection();
  const bool repeated = field.is_repeated();
  const auto store = [&](auto set, auto add, auto number) { (r->*(repeated ? add : set))(&message, &field, number); };
  using google::protobuf::Reflection;
  switch (field.cpp_type()) {
    case FieldDescriptor::CPPTYPE_DOUBLE: return store(&Reflection::SetDouble, &Reflection::AddDouble, real_number(value, path));
    case FieldDescriptor::CPPTYPE_FLOAT:
      return store(&Reflection::SetFloat, &Reflection::AddFloat, static_cast<float>(real_number(value, path)));
    case FieldDescriptor::CPPTYPE_INT32: return store(&Reflection::SetInt32, &Reflection::AddInt32, whole_number<std::int32_t>(value, path));
    case FieldDescriptor::CPPTYPE_INT64: return store(&Reflection::SetInt64, &Reflection::AddInt64, whole_number<std::int64_t>(value, path));
    case FieldDescriptor::CPPTYPE_UINT32: return store(&Reflection::SetUInt32, &Reflection::AddUInt32, whole_number<std::uint32_t>(value, path));
    case FieldDescriptor::CPPTYPE_UINT64: return store(&Reflection::SetUInt64, &Reflection::AddUInt64, whole_number<std::uint64_t>(value, path));
    case FieldDescriptor::CPPTYPE_BOOL:
      if (!value.is_boolean()) refuse(path, "is not true or false");
      return store(&Reflection::SetBool, &Reflection::AddBool, value.get<bool>());
    case FieldDescriptor::CPPTYPE_STRING:
      if (!value.is_string()) refuse(path, "is not a string");
      return store(&Reflection::SetString, &Reflection::AddString, value.get<std::string>());
    case FieldDescriptor::CPPTYPE_MESSAGE: return fill(value, repeated ? *r->AddMessage(&message, &field) : *r->MutableMessage(&message, &field), path);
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
      put(value, message, *field, member);
      continue;
    }
    if (!value.is_array()) refuse(member, "is not an array");
    for (const auto& element : value) {
      // Pairs and triples ([[a, b], ...]) go into a repeated number field row after row.
      if (element.is_array() && field->cpp_type() != FieldDescriptor::CPPTYPE_MESSAGE) {
        for (const auto& number : element) put(number, message, *field, member);
      } else {
        put(element, message, *field, member);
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
