// JSON from strangers: nlohmann 3.11.2 segfaults copying or dumping deeply nested documents and keeps
// the last of duplicate keys without a word, so the parser refuses both while it reads.
#pragma once

#include <nlohmann/json.hpp>

#include <string_view>

namespace flatcut::api {

constexpr int max_json_depth = 64;

// Throws ApiError 400: "malformed-json" (with the byte offset), "max-depth" or "duplicate-key".
nlohmann::json parse_strict_json(std::string_view text);

}  // namespace flatcut::api
