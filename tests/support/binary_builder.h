// Builds binary test files byte by byte, in either byte order.
#pragma once

#include <bit>
#include <cstring>
#include <utility>
#include <string>

namespace flatcut::testing {

class BinaryBuilder {
 public:
  explicit BinaryBuilder(std::endian order, std::string prefix = {}) : order_(order), bytes_(std::move(prefix)) {}

  template <typename T>
  BinaryBuilder& put(T value) {
    char raw[sizeof(T)];
    std::memcpy(raw, &value, sizeof(T));
    if (order_ != std::endian::native) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    }
    bytes_.append(raw, sizeof(T));
    return *this;
  }
  BinaryBuilder& text(const std::string& s) {
    bytes_ += s;
    return *this;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::endian order_;
  std::string bytes_;
};

}  // namespace flatcut::testing
