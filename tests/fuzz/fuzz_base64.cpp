// libFuzzer entry point for the strict base64 decoder of embedded mesh files, with an oracle: whatever
// it accepts must encode back (by the plain RFC 4648 encoder below) to the input, padding aside, and its
// padding, if any, must fill the last group of four; whatever it refuses must name an offset inside it.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "server/api/base64.h"

namespace {

std::string encode(std::string_view bytes) {
  static constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t group = 0;
    for (std::size_t k = 0; k < 3; ++k) group = group << 8 | (k < n ? static_cast<std::uint8_t>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < n + 1; ++k) out += alphabet[(group >> (18 - 6 * k)) & 63];
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::size_t bad_offset = 0;
  const auto decoded = flatcut::api::decode_base64(text, bad_offset);
  if (decoded) {
    std::string_view unpadded = text;
    while (!unpadded.empty() && unpadded.back() == '=') unpadded.remove_suffix(1);
    if (encode(*decoded) != unpadded) std::abort();  // accepted something that is not base64 of its result
    if (unpadded.size() < size && size % 4 != 0) std::abort();  // padding that does not complete a group
  } else if (bad_offset > size) {
    std::abort();  // the error must point into the input
  }
  return 0;
}
