#include "core/io/text_scanner.h"

#include <charconv>
#include <cmath>
#include <cstring>

namespace flatcut {
namespace {

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }

}  // namespace

std::string printable(std::string_view token) {
  constexpr std::size_t max_shown = 32;
  std::string shown;
  for (char c : token.substr(0, max_shown)) {
    shown.push_back((c >= 0x20 && c < 0x7f) ? c : '?');
  }
  if (token.size() > max_shown) shown += "...";
  return shown;
}

TextScanner::TextScanner(std::string_view text, Options options)
    : text_(text), options_(options), cursor_(text.data()), next_carriage_(text.data()), next_hash_(text.data()),
      next_line_number_(options.first_line) {
  if (text_.starts_with("\xEF\xBB\xBF")) cursor_ += 3;
}

namespace {

// The first `c` in [from, end), or end; `known` is a position found before (at or after `from`, or
// before it when it is stale), so the text is searched only past it.
const char* next_of(char c, const char* from, const char* end, const char* known) {
  if (known >= from && (known == end || *known == c)) return known;
  const void* found = std::memchr(from, c, static_cast<std::size_t>(end - from));
  return found ? static_cast<const char*>(found) : end;
}

}  // namespace

bool TextScanner::next_line() {
  const char* end = text_.data() + text_.size();
  joined_.clear();
  bool continued = false;
  while (cursor_ < end) {
    const char* line_start = cursor_;
    const char* newline = static_cast<const char*>(
        std::memchr(cursor_, '\n', static_cast<std::size_t>(end - cursor_)));
    // A lone CR (old Mac files) ends a line only where no LF follows anywhere in the line.
    const char* line_end = newline ? newline : end;
    next_carriage_ = next_of('\r', cursor_, end, next_carriage_);
    if (next_carriage_ < line_end && next_carriage_ + 1 != line_end) line_end = next_carriage_;
    cursor_ = (line_end < end) ? line_end + 1 : end;
    const std::uint64_t physical_line = next_line_number_++;

    std::string_view line(line_start, static_cast<std::size_t>(line_end - line_start));
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (options_.hash_comments) {
      next_hash_ = next_of('#', line_start, end, next_hash_);
      if (next_hash_ < line_start + line.size()) line = line.substr(0, static_cast<std::size_t>(next_hash_ - line_start));
    }
    if (!continued) line_number_ = physical_line;
    std::string_view trimmed = line;
    while (!trimmed.empty() && is_blank(trimmed.back())) trimmed.remove_suffix(1);
    if (options_.line_continuations && !trimmed.empty() && trimmed.back() == '\\') {
      trimmed.remove_suffix(1);
      joined_.append(trimmed);
      joined_.push_back(' ');
      continued = true;
      continue;
    }
    if (continued) {
      joined_.append(line);
      line_ = joined_;
    } else {
      line_ = line;
    }
    if (!at_line_end()) return true;
    joined_.clear();
    continued = false;
  }
  if (continued) {
    line_ = joined_;
    if (!at_line_end()) return true;
  }
  line_ = {};
  return false;
}

bool TextScanner::at_line_end() {
  std::size_t i = 0;
  while (i < line_.size() && (is_blank(line_[i]) || line_[i] == '\r')) ++i;
  line_.remove_prefix(i);
  return line_.empty();
}

std::string_view TextScanner::next_token() {
  if (at_line_end()) return {};
  std::size_t i = 0;
  while (i < line_.size() && !is_blank(line_[i]) && line_[i] != '\r') ++i;
  std::string_view token = line_.substr(0, i);
  line_.remove_prefix(i);
  return token;
}

std::string_view TextScanner::expect_token(const char* what) {
  std::string_view token = next_token();
  if (token.empty()) fail(std::string("expected ") + what + ", found the end of the line");
  return token;
}

void TextScanner::expect_line_end(const char* context) {
  if (!at_line_end()) {
    std::string_view extra = next_token();
    fail("unexpected token '" + printable(extra) + "' after " + context);
  }
}

double TextScanner::parse_double(std::string_view token, const char* what) const {
  // from_chars refuses a leading '+', which some exporters write.
  std::string_view digits = token;
  if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-') digits.remove_prefix(1);
  double value = 0.0;
  auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range) {
    // from_chars reports underflow (1e-400) the same way as overflow; a value too small to hold is 0.
    if (digits.find("e-") != std::string_view::npos || digits.find("E-") != std::string_view::npos) {
      return 0.0;
    }
    fail(std::string(what) + " '" + printable(token) + "' overflows a double");
  }
  if (error != std::errc() || end != digits.data() + digits.size()) {
    fail(std::string("expected ") + what + ", found '" + printable(token) + "'");
  }
  return value;
}

std::int64_t TextScanner::parse_int(std::string_view token, const char* what) const {
  std::string_view digits = token;
  if (digits.size() > 1 && digits.front() == '+' && digits[1] != '-') digits.remove_prefix(1);
  std::int64_t value = 0;
  auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (error == std::errc::result_out_of_range) {
    fail(std::string(what) + " '" + printable(token) + "' is out of the 64-bit range");
  }
  if (error != std::errc() || end != digits.data() + digits.size()) {
    fail(std::string("expected ") + what + " (an integer), found '" + printable(token) +
         "'");
  }
  return value;
}

void TextScanner::fail(const std::string& message) const {
  Location where;
  where.line = line_number_;
  throw ParseError(ErrorCode::parse_error, "line " + std::to_string(line_number_) + ": " + message, where);
}

}  // namespace flatcut
