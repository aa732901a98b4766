// Strict base64 (RFC 4648, standard alphabet, padding optional, no whitespace): mesh files inside JSON.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace flatcut::api {

// nullopt, with the offset of the first bad character in `bad_offset`, if `text` is not base64.
std::optional<std::string> decode_base64(std::string_view text, std::size_t& bad_offset);

}  // namespace flatcut::api
