// The result document as a protobuf flatcut.v1.Result (proto/flatcut.proto), filled from the JSON document
// by walking it against the message's descriptor, so that the two forms cannot drift apart: a member the
// proto lacks, or of another type, is an error (and a test). It gives the message protobuf's own JSON
// mapping gives for the same document, whose text round trip (dump, then protobuf's JSON parser) cost
// more than cutting and flattening a small mesh.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace flatcut::proto {

// Throws std::runtime_error naming the member when the document does not fit the schema.
std::string encode_result(const nlohmann::json& document);

}  // namespace flatcut::proto
