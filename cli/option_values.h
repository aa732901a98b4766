// Reading the value that follows a command-line option, strictly.
#pragma once

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string_view>

namespace flatcut::cli {

// Thrown for a malformed command line; main() prints it with the usage and exits 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The value after option args[i] (i moves onto it); `what` says what it should be ("a file").
std::string_view option_value(std::span<char*> args, std::size_t& i, const char* what = "a value");
// The value as a whole number in [minimum, maximum].
std::uint64_t whole_number_value(std::span<char*> args, std::size_t& i, std::uint64_t minimum,
                                 std::uint64_t maximum = UINT64_MAX);
// The value as a finite number.
double number_value(std::span<char*> args, std::size_t& i);

}  // namespace flatcut::cli
