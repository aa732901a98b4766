// The core's exception family. Each carries a stable machine-readable code that the server maps to an
// HTTP status and a problem+json `code`; the message is for people and names what is wrong and where.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

namespace flatcut {

// Where in the user's input a problem sits. Every field is optional: a binary file has byte offsets but
// no lines, in-memory arrays have neither.
struct Location {
  std::optional<std::uint64_t> line;         // 1-based line of a text file
  std::optional<std::uint64_t> byte_offset;  // 0-based offset into the file
  std::optional<std::uint64_t> face;         // the user's 0-based face number
  std::optional<std::uint64_t> vertex;       // the user's 0-based vertex number
};

class Error : public std::runtime_error {
 public:
  Error(std::string code, const std::string& message, Location where = {})
      : std::runtime_error(message), code_(std::move(code)), where_(where) {}
  // Stable identifier such as "parse-error"; never changes wording between releases.
  const std::string& code() const noexcept { return code_; }
  const Location& where() const noexcept { return where_; }

 private:
  std::string code_;
  Location where_;
};

// The bytes are not a well-formed file of the claimed format. Codes: "parse-error", "truncated-file",
// "unsupported-format".
class ParseError : public Error {
 public:
  using Error::Error;
};

// The input is larger than a configured cap (bytes, vertices, faces, vertices per face). Code
// "mesh-too-large" or "file-too-large"; the message states the limit.
class LimitError : public Error {
 public:
  using Error::Error;
};

// The mesh parsed but cannot be used: unrepairable defects, or any defect in strict mode. The defect list
// itself travels in InvalidMeshError (mesh/intake.h), which derives from this.
class MeshError : public Error {
 public:
  using Error::Error;
};

}  // namespace flatcut
