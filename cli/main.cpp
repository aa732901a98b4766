// flatcut: the command-line tool over the core library.
#include <iostream>
#include <span>
#include <string_view>

#include "cli/cut_command.h"
#include "cli/exit_codes.h"
#include "cli/flatten_command.h"
#include "cli/info_command.h"
#include "cli/mesh_arguments.h"
#include "core/platform/heap_policy.h"

namespace {

constexpr const char* usage =
    "usage: flatcut COMMAND [arguments]\n"
    "commands:\n"
    "  info MESH     counts, pieces, defects and repairs of a mesh (OBJ, OFF, PLY, STL)\n"
    "  cut MESH      seams through the high-curvature vertices, and the mesh opened along them\n"
    "  flatten MESH  the seams and the flattened 2D pattern with its distortion metrics\n"
    "Run 'flatcut COMMAND --help' for a command's options.\n"
    "Exit codes: 0 ok, 2 usage error, 3 bad input.\n";

}  // namespace

int main(int argc, char** argv) {
  using namespace flatcut::cli;
  flatcut::keep_freed_memory_for_reuse();
  std::span<char*> args(argv + 1, static_cast<std::size_t>(argc > 0 ? argc - 1 : 0));
  if (args.empty()) {
    std::cerr << usage;
    return exit_usage;
  }
  const std::string_view command = args[0];
  if (command == "--help" || command == "-h" || command == "help") {
    std::cout << usage;
    return exit_ok;
  }
  auto rest = args.subspan(1);
  const bool wants_help = !rest.empty() && (std::string_view(rest[0]) == "--help" || std::string_view(rest[0]) == "-h");
  try {
    if (command == "info") {
      if (wants_help) {
        std::cout << info_help();
        return exit_ok;
      }
      return run_info(rest);
    }
    if (command == "cut") {
      if (wants_help) {
        std::cout << cut_help();
        return exit_ok;
      }
      return run_cut(rest);
    }
    if (command == "flatten") {
      if (wants_help) {
        std::cout << flatten_help();
        return exit_ok;
      }
      return run_flatten(rest);
    }
    throw UsageError("unknown command '" + std::string(command) + "'");
  } catch (const UsageError& error) {
    std::cerr << "flatcut: " << error.what() << "\n" << usage;
    return exit_usage;
  }
}
