#include "cli/info_command.h"

#include <iostream>
#include <string_view>

#include "cli/exit_codes.h"
#include "cli/job_arguments.h"
#include "cli/mesh_arguments.h"
#include "document/report_json.h"

namespace flatcut::cli {

std::string info_help() {
  return "usage: flatcut info MESH [options]\n"
         "Reads MESH, validates and repairs it, and prints its counts, connected pieces (boundary loops,\n"
         "Euler characteristic, genus), every defect found and every repair made.\n"
         "options:\n"
         "  --json                print one JSON document instead of text\n" +
         mesh_options_help() + parameter_flags_help(document::ParameterScope::intake);
}

namespace {

void print_elements(std::ostream& out, const Elements& elements) {
  constexpr std::size_t shown = 10;
  auto list = [&](const char* name, const auto& ids, auto print) {
    if (ids.empty()) return;
    out << "      " << name << ":";
    for (std::size_t i = 0; i < ids.size() && i < shown; ++i) {
      out << ' ';
      print(ids[i]);
    }
    if (ids.size() > shown) out << " ... (" << ids.size() - shown << " more)";
    out << '\n';
  };
  auto number = [&](std::uint32_t id) { out << id; };
  list("faces", elements.faces, number);
  list("vertices", elements.vertices, number);
  list("edges", elements.edges, [&](const std::array<std::uint32_t, 2>& e) { out << e[0] << '-' << e[1]; });
}

void print_text(std::ostream& out, const MeshArguments& arguments, const PolygonSoup& soup,
                const IntakeResult& intake) {
  const SurfaceMesh& mesh = intake.mesh;
  out << arguments.path << ": " << to_string(soup.format) << ", " << intake.report.input_vertices
      << " vertices and " << intake.report.input_faces << " faces in the file\n";
  out << "cleaned mesh: " << mesh.topology.n_vertices() << " vertices, " << mesh.topology.n_edges()
      << " edges, " << mesh.topology.n_faces() << " triangles, " << mesh.components.size() << " piece"
      << (mesh.components.size() == 1 ? "" : "s") << '\n';
  for (std::size_t i = 0; i < mesh.components.size(); ++i) {
    const ComponentInfo& c = mesh.components[i];
    out << "  piece " << i << ": V=" << c.vertices << " E=" << c.edges << " F=" << c.faces
        << ", boundary loops " << c.boundary_loops << ", Euler characteristic " << c.euler_characteristic
        << ", genus " << c.genus << (c.boundary_loops == 0 ? " (closed)" : "") << '\n';
  }
  out << "defects: " << (intake.report.defects.empty() ? "none" : "") << '\n';
  for (const Defect& d : intake.report.defects) {
    out << "  " << to_string(d.kind) << " x" << d.count << ": " << d.detail << '\n';
    print_elements(out, d.elements);
  }
  out << "repairs: " << (intake.report.repairs.empty() ? "none" : "") << '\n';
  for (const Repair& r : intake.report.repairs) {
    out << "  " << to_string(r.kind) << ": " << r.detail << '\n';
    print_elements(out, r.elements);
  }
  if (intake.report.coincident_vertices_kept > 0) {
    out << "coincident vertices kept apart (not welded): " << intake.report.coincident_vertices_kept << '\n';
  }
  if (!intake.report.skipped_statements.empty()) {
    out << "skipped statements:\n";
    for (const SkippedStatement& s : intake.report.skipped_statements) {
      out << "  '" << s.keyword << "' x" << s.count << ", first on line " << s.first_line << '\n';
    }
  }
}

}  // namespace

int run_info(std::span<char*> args) {
  MeshArguments arguments;
  document::JobSettings settings;
  bool json = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view arg = args[i];
    if (arg == "--json") {
      json = true;
    } else if (!parse_mesh_option(args, i, arguments) &&
               !parse_parameter_flag(args, i, document::ParameterScope::intake, settings)) {
      take_mesh_path(arg, arguments, "info");
    }
  }
  if (arguments.path.empty()) throw UsageError("info needs a MESH file");
  IntakeOptions& intake_options = settings.options.cut.intake;
  intake_options.limits = arguments.limits;

  try {
    const PolygonSoup soup = read_mesh_timed(arguments).soup;
    const IntakeResult intake = build_mesh(soup, intake_options);
    if (json) {
      nlohmann::json document = input_summary_json(intake);
      document["file"] = arguments.path;
      document["format"] = to_string(soup.format);
      std::cout << document.dump(2) << '\n';
    } else {
      print_text(std::cout, arguments, soup, intake);
    }
    return exit_ok;
  } catch (const Error& error) {
    if (json) {
      std::cout << nlohmann::json{{"file", arguments.path}, {"error", error_json(error)}}.dump(2) << '\n';
    }
    std::cerr << "flatcut: " << arguments.path << ": " << error.what() << '\n';
    return exit_bad_input;
  }
}

}  // namespace flatcut::cli
