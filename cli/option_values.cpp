#include "cli/option_values.h"

#include <charconv>
#include <cmath>
#include <string>

namespace flatcut::cli {

std::string_view option_value(std::span<char*> args, std::size_t& i, const char* what) {
  if (i + 1 >= args.size()) throw UsageError(std::string(args[i]) + " needs " + what);
  return args[++i];
}

std::uint64_t whole_number_value(std::span<char*> args, std::size_t& i, std::uint64_t minimum, std::uint64_t maximum) {
  const std::string option = args[i];
  const std::string_view text = option_value(args, i, "a whole number");
  std::uint64_t value = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value < minimum ||
      value > maximum) {
    const std::string range = maximum == UINT64_MAX ? "of at least " + std::to_string(minimum)
                                                    : "from " + std::to_string(minimum) + " to " + std::to_string(maximum);
    throw UsageError(option + " needs a whole number " + range + ", not '" + std::string(text) + "'");
  }
  return value;
}

double number_value(std::span<char*> args, std::size_t& i) {
  const std::string option = args[i];
  const std::string_view text = option_value(args, i, "a number");
  double value = 0.0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    throw UsageError(option + " needs a number, not '" + std::string(text) + "'");
  }
  return value;
}

}  // namespace flatcut::cli
