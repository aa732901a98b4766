// The result document as a protobuf flatcut.v1.Result (proto/flatcut.proto): the JSON document read
// into the message by protobuf's own JSON mapping, after flattening its nested number arrays, so that
// the two forms cannot drift apart (a field the proto lacks is an error, and a test).
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace flatcut::proto {

// Throws std::runtime_error naming the field when the document does not fit the schema.
std::string encode_result(const nlohmann::json& document);

}  // namespace flatcut::proto
