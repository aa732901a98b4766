// `flatcut flatten MESH -o result.json`: seams, the 2D pattern, its metrics, and pattern files.
#pragma once

#include <span>
#include <string>

namespace flatcut::cli {

// The usage and every option, for --help.
std::string flatten_help();

// args: everything after "flatten". Returns the exit code.
int run_flatten(std::span<char*> args);

}  // namespace flatcut::cli
