// `flatcut info MESH`: what the intake makes of a mesh file.
#pragma once

#include <span>
#include <string>

namespace flatcut::cli {

// The usage and every option, for --help.
std::string info_help();

// args: everything after "info". Returns the exit code.
int run_info(std::span<char*> args);

}  // namespace flatcut::cli
