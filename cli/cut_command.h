// `flatcut cut MESH -o result.json`: the seams of a mesh and the opened mesh, as the result document.
#pragma once

#include <span>
#include <string>

namespace flatcut::cli {

// The usage and every option, for --help.
std::string cut_help();

// args: everything after "cut". Returns the exit code.
int run_cut(std::span<char*> args);

}  // namespace flatcut::cli
