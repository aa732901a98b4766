// Lower-case hexadecimal digits, for job ids and digests.
#pragma once

#include <cstdint>
#include <string>

namespace flatcut::jobs {

// Appends the low `digits` hex digits of `value`, most significant first (zero-padded).
inline void append_hex(std::string& out, std::uint64_t value, int digits) {
  static constexpr char alphabet[] = "0123456789abcdef";
  for (int shift = 4 * (digits - 1); shift >= 0; shift -= 4) out += alphabet[(value >> shift) & 15];
}

}  // namespace flatcut::jobs
