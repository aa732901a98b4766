// Line and token scanner shared by the text readers (OBJ, OFF, ASCII PLY, ASCII STL). Accepts a UTF-8 BOM,
// LF, CRLF and lone CR line ends, tabs, '#' comments (when enabled) and, for OBJ, '\' line continuations.
// Numbers are parsed with std::from_chars, strictly: the whole token must be the number.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "core/errors.h"

namespace flatcut {

// A token as quoted in an error message: at most 32 characters, bytes outside printable ASCII shown as
// '?', because uploads may be binary garbage and messages end up in JSON, which must be valid UTF-8.
std::string printable(std::string_view token);

class TextScanner {
 public:
  struct Options {
    bool hash_comments = true;       // '#' starts a comment that runs to the end of the line
    bool line_continuations = false; // a line ending in '\' continues on the next one (OBJ)
    std::uint64_t first_line = 1;    // number of the text's first line (a body after a header)
  };

  TextScanner(std::string_view text, Options options);

  // Moves to the next line that has a token; false at the end of the text.
  bool next_line();
  // 1-based number of the current line (of its first physical line, for continued lines).
  std::uint64_t line_number() const { return line_number_; }
  // Next token of the current line; empty once the line is used up.
  std::string_view next_token();
  bool at_line_end();
  // Byte offset of the cursor (the start of the unread rest), for binary payloads after a text header.
  std::size_t offset() const { return static_cast<std::size_t>(cursor_ - text_.data()); }

  double parse_double(std::string_view token, const char* what) const;
  std::int64_t parse_int(std::string_view token, const char* what) const;
  // Throws ParseError at the current line with the given message.
  [[noreturn]] void fail(const std::string& message) const;
  // The next token, which must exist: a missing one is a parse error naming `what`.
  std::string_view expect_token(const char* what);
  double expect_double(const char* what) { return parse_double(expect_token(what), what); }
  std::int64_t expect_int(const char* what) { return parse_int(expect_token(what), what); }
  // Throws unless the current line has no tokens left.
  void expect_line_end(const char* context);

 private:
  std::string_view text_;
  Options options_;
  const char* cursor_;              // start of the next physical line
  // The first '\r' and '#' at or after the cursor (the text's end if none): each is searched for
  // again only once the cursor passes it, so the text is scanned for them once, not line by line.
  const char* next_carriage_;
  const char* next_hash_;
  std::string_view line_;           // rest of the current logical line
  std::string joined_;              // storage for a line assembled from continuations
  std::uint64_t line_number_ = 0;   // of the current logical line
  std::uint64_t next_line_number_;
};

}  // namespace flatcut
