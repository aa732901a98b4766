// Where a subcommand writes its result: `-o FILE`, or standard output for `-o -`.
#pragma once

#include <span>
#include <string>

namespace flatcut::cli {

// Consumes `-o FILE` / `--output FILE` at argument i; returns whether it did.
bool parse_output_option(std::span<char*> args, std::size_t& i, std::string& output);

// Writes `text` and a newline to `output` ("-" for standard output). On failure prints why and returns
// false.
bool write_output(const std::string& output, const std::string& text);

}  // namespace flatcut::cli
