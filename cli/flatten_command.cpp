#include "cli/flatten_command.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <optional>
#include <string_view>

#include "cli/exit_codes.h"
#include "cli/job_arguments.h"
#include "cli/mesh_arguments.h"
#include "cli/result_output.h"
#include "core/export/pattern_files.h"
#include "core/export/pattern_print.h"
#include "core/pipeline/flatten_pipeline.h"
#include "document/result_json.h"

namespace flatcut::cli {

std::string flatten_help() {
  return "usage: flatcut flatten MESH -o RESULT.json [options]\n"
         "Cuts MESH open where flattening it would stretch the surface past --max-strain (strategy strain, the\n"
         "default), or as the paper does (curvature, flips, auto), flattens every piece by the spring-mass\n"
         "energy model, splits pieces that overlap themselves, lays the pieces out side by side at true scale\n"
         "and writes the result document with pattern.vertices, metrics and each piece against the strain\n"
         "bound. A pattern that is not fit to use (a piece over the bound, flipped triangles, area distortion\n"
         "over 1) says so on the last line and in the result's verdict.\n"
         "options:\n"
         "  -o, --output FILE     where to write the result document ('-' for standard output; required)\n"
         "  --svg FILE            the pattern as SVG at true scale: outlines, seams in red\n"
         "  --svg-strain          shade the SVG's faces by their largest edge strain, white at max_strain\n"
         "  --obj FILE            the pattern as OBJ: 3D positions, vt per opened vertex, a group per piece\n"
         "  --dxf FILE            the pattern as DXF R12: sew lines on layer OUTLINE, cut lines on CUT, seams\n"
         "                        on SEAM, notches on NOTCH, labels on ANNOTATION\n"
         "  --dxf-aama FILE       the pattern as DXF in the AAMA / ASTM D6673 layout: a block per piece with\n"
         "                        its boundary (1), turn and curve points (2, 3), notches (4), grain line (7),\n"
         "                        sew line (14) and annotation (15); in mm (units mm, cm, m) or inches\n"
         "  --pdf FILE            the pattern to print at true size (--paper, --print-scale): tiles of A4,\n"
         "                        Letter or A0 after a cover with a test square and the tiles' map, or one\n"
         "                        plotter page\n"
         "  --marker-svg FILE, --marker-dxf FILE\n"
         "                        the marker: the pieces nested on a strip --nest-width wide (SVG; DXF R12)\n" +
         mesh_options_help() + parameter_flags_help(document::ParameterScope::flatten);
}

namespace {

// The seams of the earlier result document in `path` (--seams-result). Throws Error(invalid_parameter)
// for a file that cannot be read or is not a result document.
EarlierSeams read_earlier_seams(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::invalid_parameter, "seams_result: cannot read " + path);
  const nlohmann::json result = nlohmann::json::parse(in, nullptr, false);
  if (result.is_discarded()) throw Error(ErrorCode::invalid_parameter, "seams_result: " + path + " is not JSON");
  return document::earlier_seams(result);
}

}  // namespace

int run_flatten(std::span<char*> args) {
  MeshArguments mesh;
  document::JobSettings settings;
  std::string output, svg, obj, dxf, dxf_aama, pdf, marker_svg, marker_dxf;
  bool svg_strain = false;
  const std::map<std::string_view, std::string*> pattern_files = {
      {"--svg", &svg}, {"--obj", &obj}, {"--dxf", &dxf}, {"--dxf-aama", &dxf_aama}, {"--pdf", &pdf},
      {"--marker-svg", &marker_svg}, {"--marker-dxf", &marker_dxf}};
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view arg = args[i];
    if (parse_output_option(args, i, output)) {
    } else if (const auto file = pattern_files.find(arg); file != pattern_files.end()) {
      *file->second = option_value(args, i, "a file");
    } else if (arg == "--svg-strain") {
      svg_strain = true;
    } else if (!parse_mesh_option(args, i, mesh) &&
               !parse_parameter_flag(args, i, document::ParameterScope::flatten, settings)) {
      take_mesh_path(arg, mesh, "flatten");
    }
  }
  if (mesh.path.empty()) throw UsageError("flatten needs a MESH file");
  if (output.empty()) throw UsageError("flatten needs -o RESULT.json");
  if ((!marker_svg.empty() || !marker_dxf.empty()) && !(settings.nest_width > 0.0)) {
    throw UsageError("--marker-svg and --marker-dxf need --nest-width");
  }
  FlattenJobOptions& options = settings.options;
  options.cut.intake.limits = mesh.limits;

  try {
    if (settings.seams_result) options.cut.earlier = read_earlier_seams(*settings.seams_result);
    const TimedSoup input = read_mesh_timed(mesh);
    FlattenJobResult result = run_flatten_job(input.soup, document::flatten_options(settings));
    result.cut.timings.load += input.read_ms;
    result.cut.timings.total += input.read_ms;
    const PatternView view = document::pattern_view(settings, result, std::filesystem::path(mesh.path).stem().string());
    const PatternDrawing drawing(view);
    const std::optional<Marker> marker =
        settings.nest_width > 0.0 ? std::optional(nest_pattern(drawing, document::nest_options(settings))) : std::nullopt;
    const nlohmann::json document = marker ? flatten_result_json(result, settings, *marker) : flatten_result_json(result, settings);
    if (!write_output(output, document.dump())) return exit_bad_input;
    for (const auto& [path, write] :
         {std::pair<std::string, std::function<void(std::ostream&)>>{svg, [&](std::ostream& o) { write_pattern_svg(o, drawing, svg_strain); }},
          {obj, [&](std::ostream& o) { write_pattern_obj(o, view); }},
          {dxf, [&](std::ostream& o) { write_pattern_dxf(o, drawing); }},
          {dxf_aama, [&](std::ostream& o) { write_pattern_dxf_aama(o, drawing); }},
          {pdf, [&](std::ostream& o) { write_pattern_pdf(o, drawing, document::print_options(settings)); }},
          {marker_svg, [&](std::ostream& o) { write_marker_svg(o, drawing, *marker); }},
          {marker_dxf, [&](std::ostream& o) { write_marker_dxf(o, drawing, *marker); }}}) {
      if (path.empty()) continue;
      std::ofstream file(path, std::ios::binary);
      write(file);
      if (!file) {
        std::cerr << "flatcut: cannot write " << path << '\n';
        return exit_bad_input;
      }
    }
    const PatternMetrics& m = result.metrics;
    if (result.cut.cut.curvature_spread) {
      std::cerr << mesh.path << ": curvature spread evenly (" << result.cut.cut.candidates.size()
                << " candidates): no curvature cuts, the flip cuts decide\n";
    }
    std::cerr << mesh.path << ": " << result.cut.cut.seams.size() << " seams (" << result.strain_cuts << " for strain, "
              << result.flip_cuts << " from flips, " << result.overlap_cuts << " splitting overlaps), "
              << result.cut.opened.pieces.size() << " pieces; area distortion " << m.area_distortion
              << ", edge-length distortion " << m.edge_length_distortion << ", " << m.flipped_triangles
              << " flipped triangles, " << m.outline_crossings << " outline crossings, overlap share " << m.overlap_share << "; "
              << result.cut.timings.total << " ms\n";
    if (marker && marker->nested) {
      std::cerr << mesh.path << ": marker " << marker->width << " wide, " << marker->length << " long, utilisation "
                << marker->utilisation << '\n';
    } else if (marker) {
      std::cerr << mesh.path << ": no marker: " << marker->why << '\n';
    }
    if (!result.verdict.good) {
      std::cerr << mesh.path << ": NOT A GOOD PATTERN:";
      for (std::size_t i = 0; i < result.verdict.problems.size(); ++i) std::cerr << (i ? "; " : " ") << result.verdict.problems[i];
      std::cerr << '\n';
    }
    return exit_ok;
  } catch (const Error& error) {
    std::cerr << "flatcut: " << mesh.path << ": " << error.what() << '\n';
    return exit_bad_input;
  }
}

}  // namespace flatcut::cli
