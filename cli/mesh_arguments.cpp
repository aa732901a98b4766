#include "cli/mesh_arguments.h"

#include <chrono>
#include <string_view>

#include "core/io/mesh_reader.h"

namespace flatcut::cli {

std::string mesh_options_help() {
  const ReadLimits defaults;
  return "  --format F            read MESH as obj, off, ply or stl (default: from its extension or content)\n"
         "  --max-bytes N         largest file accepted (default " + std::to_string(defaults.max_bytes) + ")\n"
         "  --max-vertices N      most vertices accepted (default " + std::to_string(defaults.max_vertices) + ")\n"
         "  --max-faces N         most faces accepted, after triangulation (default " + std::to_string(defaults.max_faces) + ")\n";
}

bool parse_mesh_option(std::span<char*> args, std::size_t& i, MeshArguments& out) {
  const std::string_view arg = args[i];
  if (arg == "--format") {
    const std::string_view name = option_value(args, i);
    out.format = parse_format(name);
    if (!out.format) throw UsageError("--format takes obj, off, ply or stl, not '" + std::string(name) + "'");
  } else if (arg == "--max-bytes") {
    out.limits.max_bytes = whole_number_value(args, i, 1);
  } else if (arg == "--max-vertices") {
    out.limits.max_vertices = whole_number_value(args, i, 1);
  } else if (arg == "--max-faces") {
    out.limits.max_faces = whole_number_value(args, i, 1);
  } else {
    return false;
  }
  return true;
}

void take_mesh_path(std::string_view arg, MeshArguments& out, const char* command) {
  if (arg.starts_with("-")) throw UsageError("unknown option " + std::string(arg));
  if (!out.path.empty()) throw UsageError(std::string(command) + " takes one MESH, got a second: " + std::string(arg));
  out.path = arg;
}

TimedSoup read_mesh_timed(const MeshArguments& arguments) {
  const auto start = std::chrono::steady_clock::now();
  TimedSoup timed{read_mesh_file(arguments.path, arguments.format, arguments.limits), 0.0};
  timed.read_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return timed;
}

}  // namespace flatcut::cli
