// `flatcut flatten MESH -o result.json`: seams, the 2D pattern, its metrics, and pattern files.
#pragma once

#include <span>

namespace flatcut::cli {

extern const char* const flatten_help;

// args: everything after "flatten". Returns the exit code.
int run_flatten(std::span<char*> args);

}  // namespace flatcut::cli
