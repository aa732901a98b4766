// `flatcut info MESH`: what the intake makes of a mesh file.
#pragma once

#include <span>

namespace flatcut::cli {

extern const char* const info_help;

// args: everything after "info". Returns the exit code.
int run_info(std::span<char*> args);

}  // namespace flatcut::cli
