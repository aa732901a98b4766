// The options every subcommand that reads a mesh accepts beside the job parameters: which file, in
// which format, and the caps on its size.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "cli/option_values.h"
#include "core/io/read_limits.h"
#include "core/mesh/polygon_soup.h"

namespace flatcut::cli {

struct MeshArguments {
  std::string path;
  std::optional<MeshFormat> format;  // --format obj|off|ply|stl; else from the extension or the bytes
  ReadLimits limits;                 // --max-faces N, --max-vertices N, --max-bytes N
};

// Help text for the options above, one per line.
std::string mesh_options_help();

// Consumes argument i (and its value) if it is a mesh option; returns whether it did.
bool parse_mesh_option(std::span<char*> args, std::size_t& i, MeshArguments& out);

// Takes an argument no option claimed: the MESH path, once. Throws UsageError for an unknown option or a
// second path; `command` names the subcommand in the message.
void take_mesh_path(std::string_view arg, MeshArguments& out, const char* command);

// Reads the mesh the arguments name (throws what read_mesh_file throws) and how long that took.
struct TimedSoup {
  PolygonSoup soup;
  double read_ms = 0.0;
};
TimedSoup read_mesh_timed(const MeshArguments& arguments);

}  // namespace flatcut::cli
