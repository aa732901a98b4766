#include "core/io/text_scanner.h"

#include <gtest/gtest.h>

#include <cmath>

#include "expect_error.h"

namespace flatcut {
namespace {

std::vector<std::string> tokens_of_lines(std::string_view text, TextScanner::Options options = {}) {
  TextScanner scanner(text, options);
  std::vector<std::string> lines;
  while (scanner.next_line()) {
    std::string line = std::to_string(scanner.line_number()) + ":";
    for (auto token = scanner.next_token(); !token.empty(); token = scanner.next_token()) {
      line += " " + std::string(token);
    }
    lines.push_back(line);
  }
  return lines;
}

TEST(TextScanner, AcceptsBomCrlfLoneCrTabsAndComments) {
  EXPECT_EQ(tokens_of_lines("\xEF\xBB\xBFv 1\t2  3 \r\n# comment\r\n\r\nf 1 2 3 # tail\r\n"),
            (std::vector<std::string>{"1: v 1 2 3", "4: f 1 2 3"}));
  EXPECT_EQ(tokens_of_lines("a 1\rb 2\r"), (std::vector<std::string>{"1: a 1", "2: b 2"}));
}

TEST(TextScanner, JoinsBackslashContinuationsAndKeepsTheFirstLineNumber) {
  TextScanner::Options options{.hash_comments = true, .line_continuations = true};
  EXPECT_EQ(tokens_of_lines("f 1 \\\n 2 \\\r\n3\nv 0 0 0\n", options),
            (std::vector<std::string>{"1: f 1 2 3", "4: v 0 0 0"}));
}

TEST(TextScanner, ParsesNumbersStrictly) {
  TextScanner scanner("x", {});
  EXPECT_EQ(scanner.parse_double("+1.5", "a number"), 1.5);
  EXPECT_EQ(scanner.parse_double("1e-400", "a number"), 0.0);
  EXPECT_TRUE(std::isnan(scanner.parse_double("nan", "a number")));  // refused later, with the vertex named
  testing::expect_error([&] { scanner.parse_double("1e400", "a coordinate"); }, "parse-error", "overflows a double");
  testing::expect_error([&] { scanner.parse_double("1.5x", "a coordinate"); }, "parse-error", "found '1.5x'");
  testing::expect_error([&] { scanner.parse_int("99999999999999999999", "an index"); }, "parse-error",
                        "out of the 64-bit range");
  testing::expect_error([&] { scanner.parse_int("1.5", "an index"); }, "parse-error", "(an integer)");
}

TEST(TextScanner, QuotesBinaryGarbageAsPrintableAscii) {
  EXPECT_EQ(printable(std::string_view("a\x01\xff" "b", 4)), "a??b");
  EXPECT_EQ(printable(std::string(40, 'x')), std::string(32, 'x') + "...");
}

}  // namespace
}  // namespace flatcut
