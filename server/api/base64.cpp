#include "server/api/base64.h"

namespace flatcut::api {

std::optional<std::string> decode_base64(std::string_view text, std::size_t& bad_offset) {
  std::size_t length = text.size();
  while (length > 0 && text[length - 1] == '=' && text.size() - length < 2) --length;
  // Padding, when there is any, completes the last group of four; a lone character is no byte.
  const bool padded = length < text.size();
  if (length % 4 == 1 || (padded && text.size() % 4 != 0)) {
    bad_offset = length;
    return std::nullopt;
  }
  std::string out;
  out.reserve(length / 4 * 3 + 2);
  std::uint32_t bits = 0;
  int count = 0;
  for (std::size_t i = 0; i < length; ++i) {
    const char c = text[i];
    int value;
    if (c >= 'A' && c <= 'Z') value = c - 'A';
    else if (c >= 'a' && c <= 'z') value = c - 'a' + 26;
    else if (c >= '0' && c <= '9') value = c - '0' + 52;
    else if (c == '+') value = 62;
    else if (c == '/') value = 63;
    else {
      bad_offset = i;
      return std::nullopt;
    }
    bits = (bits << 6) | static_cast<std::uint32_t>(value);
    if (++count == 4) {
      out.push_back(static_cast<char>((bits >> 16) & 0xff));
      out.push_back(static_cast<char>((bits >> 8) & 0xff));
      out.push_back(static_cast<char>(bits & 0xff));
      bits = 0;
      count = 0;
    }
  }
  // The bits past the last whole byte must be zero (RFC 4648 3.5): one text, one decoding.
  if ((count == 2 && (bits & 0xf) != 0) || (count == 3 && (bits & 0x3) != 0)) {
    bad_offset = length - 1;
    return std::nullopt;
  }
  if (count == 2) out.push_back(static_cast<char>((bits >> 4) & 0xff));
  if (count == 3) {
    out.push_back(static_cast<char>((bits >> 10) & 0xff));
    out.push_back(static_cast<char>((bits >> 2) & 0xff));
  }
  return out;
}

}  // namespace flatcut::api
