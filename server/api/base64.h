// Strict base64 (RFC 4648, standard alphabet, padding optional but complete when present, the bits past
// the last byte zero, no whitespace): mesh files inside JSON. One text has one decoding.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace flatcut::api {

// nullopt, with the offset of the first bad character in `bad_offset`, if `text` is not base64.
std::optional<std::string> decode_base64(std::string_view text, std::size_t& bad_offset);

}  // namespace flatcut::api
