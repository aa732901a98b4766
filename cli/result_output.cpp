#include "cli/result_output.h"

#include <fstream>
#include <iostream>
#include <string_view>

#include "cli/option_values.h"

namespace flatcut::cli {

bool parse_output_option(std::span<char*> args, std::size_t& i, std::string& output) {
  const std::string_view arg = args[i];
  if (arg != "-o" && arg != "--output") return false;
  output = option_value(args, i, "a file");
  return true;
}

bool write_output(const std::string& output, const std::string& text) {
  if (output == "-") {
    std::cout << text << '\n';
    return static_cast<bool>(std::cout);
  }
  std::ofstream file(output);
  file << text << '\n';
  if (!file) std::cerr << "flatcut: cannot write " << output << '\n';
  return static_cast<bool>(file);
}

}  // namespace flatcut::cli
