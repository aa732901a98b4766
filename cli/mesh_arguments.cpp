#include "cli/mesh_arguments.h"

#include <charconv>
#include <chrono>
#include <string_view>

#include "core/io/mesh_reader.h"

namespace flatcut::cli {

const char* const mesh_options_help =
    "  --format F          read MESH as obj, off, ply or stl (default: from its extension or content)\n"
    "  --strict            refuse any defect instead of repairing it\n"
    "  --max-bytes N       largest file accepted (default 268435456)\n"
    "  --max-vertices N    most vertices accepted (default 10000000)\n"
    "  --max-faces N       most faces accepted, after triangulation (default 20000000)\n";

namespace {

std::string_view value_of(std::span<char*> args, std::size_t& i) {
  if (i + 1 >= args.size()) throw UsageError(std::string(args[i]) + " needs a value");
  return args[++i];
}

std::uint64_t count_of(std::span<char*> args, std::size_t& i) {
  const std::string option = args[i];
  std::string_view text = value_of(args, i);
  std::uint64_t value = 0;
  auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || end != text.data() + text.size() || value == 0) {
    throw UsageError(option + " needs a positive whole number, not '" + std::string(text) + "'");
  }
  return value;
}

}  // namespace

bool parse_mesh_option(std::span<char*> args, std::size_t& i, MeshArguments& out) {
  const std::string_view arg = args[i];
  if (arg == "--format") {
    std::string_view name = value_of(args, i);
    out.format = parse_format(name);
    if (!out.format) throw UsageError("--format takes obj, off, ply or stl, not '" + std::string(name) + "'");
  } else if (arg == "--strict") {
    out.intake.mode = IntakeMode::strict;
  } else if (arg == "--max-bytes") {
    out.limits().max_bytes = count_of(args, i);
  } else if (arg == "--max-vertices") {
    out.limits().max_vertices = count_of(args, i);
  } else if (arg == "--max-faces") {
    out.limits().max_faces = count_of(args, i);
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
  TimedSoup timed{read_mesh_file(arguments.path, arguments.format, arguments.limits()), 0.0};
  timed.read_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return timed;
}

}  // namespace flatcut::cli
