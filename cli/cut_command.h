// `flatcut cut MESH -o result.json`: the seams of a mesh and the opened mesh, as the result document.
#pragma once

#include <span>

namespace flatcut::cli {

extern const char* const cut_help;

// args: everything after "cut". Returns the exit code.
int run_cut(std::span<char*> args);

}  // namespace flatcut::cli
