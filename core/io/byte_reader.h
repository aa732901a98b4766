// Bounds-checked cursor over a binary payload: every read that would pass the end throws ParseError
// "truncated-file" naming what was being read, the bytes it needs and the bytes that remain.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include "core/errors.h"

namespace flatcut {

class ByteReader {
 public:
  ByteReader(std::string_view bytes, std::size_t start, std::endian order)
      : bytes_(bytes), offset_(start), order_(order) {}

  std::size_t offset() const { return offset_; }
  std::size_t remaining() const { return bytes_.size() - offset_; }

  // Throws "truncated-file" unless `count` more bytes are there; `what` names the record being read.
  void require(std::uint64_t count, const char* what) const {
    if (count > remaining()) {
      Location where;
      where.byte_offset = offset_;
      throw ParseError(ErrorCode::truncated_file,
                       std::string("file ends inside ") + what + " at byte " + std::to_string(offset_) +
                           ": needs " + std::to_string(count) + " more bytes, " +
                           std::to_string(remaining()) + " remain",
                       where);
    }
  }

  template <typename T>
  T read(const char* what) {
    require(sizeof(T), what);
    return read_unchecked<T>();
  }

  // Caller has already require()d the bytes (one check for a whole record in hot loops).
  template <typename T>
  T read_unchecked() {
    T value;
    std::memcpy(&value, bytes_.data() + offset_, sizeof(T));
    offset_ += sizeof(T);
    if (order_ != std::endian::native && sizeof(T) > 1) value = byteswapped(value);
    return value;
  }

  void skip(std::uint64_t count, const char* what) {
    require(count, what);
    offset_ += static_cast<std::size_t>(count);
  }

 private:
  template <typename T>
  static T byteswapped(T value) {
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    std::memcpy(&value, raw, sizeof(T));
    return value;
  }

  std::string_view bytes_;
  std::size_t offset_;
  std::endian order_;
};

}  // namespace flatcut
