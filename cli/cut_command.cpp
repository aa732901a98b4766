#include "cli/cut_command.h"

#include <iostream>
#include <string_view>

#include "cli/exit_codes.h"
#include "cli/job_arguments.h"
#include "cli/mesh_arguments.h"
#include "cli/result_output.h"
#include "core/pipeline/cut_pipeline.h"
#include "document/report_json.h"
#include "document/result_json.h"

namespace flatcut::cli {

std::string cut_help() {
  return "usage: flatcut cut MESH -o RESULT.json [options]\n"
         "Finds the seams of MESH (Wang et al.: cuts from the boundary through every vertex of high Gaussian\n"
         "curvature, plus the cuts that make every piece a topological disk), opens the mesh along them and\n"
         "writes the result document (format flatcut.result/1). A summary goes to standard error.\n"
         "options:\n"
         "  -o, --output FILE     where to write the result document ('-' for standard output; required)\n" +
         mesh_options_help() + parameter_flags_help(document::ParameterScope::cut);
}

int run_cut(std::span<char*> args) {
  MeshArguments mesh;
  document::JobSettings settings;
  std::string output;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view arg = args[i];
    if (!parse_output_option(args, i, output) && !parse_mesh_option(args, i, mesh) &&
        !parse_parameter_flag(args, i, document::ParameterScope::cut, settings)) {
      take_mesh_path(arg, mesh, "cut");
    }
  }
  if (mesh.path.empty()) throw UsageError("cut needs a MESH file");
  if (output.empty()) throw UsageError("cut needs -o RESULT.json");
  CutJobOptions& options = settings.options.cut;
  options.intake.limits = mesh.limits;

  try {
    const TimedSoup input = read_mesh_timed(mesh);
    CutJobResult result = run_cut_job(input.soup, options);
    result.timings.load += input.read_ms;
    result.timings.total += input.read_ms;
    const nlohmann::json document = cut_result_json(result, settings);
    if (!write_output(output, document.dump())) return exit_bad_input;
    std::cerr << mesh.path << ": " << result.cut.candidates.size() << " candidates (kappa > " << result.cut.epsilon
              << "), " << result.cut.seams.size() << " seams, " << document["seams"]["edges"].size()
              << " seam edges of total length " << document["seams"]["length"].get<double>() << ", "
              << result.opened.pieces.size() << " pieces; " << result.timings.total << " ms\n";
    return exit_ok;
  } catch (const Error& error) {
    std::cerr << "flatcut: " << mesh.path << ": " << error.what() << '\n';
    return exit_bad_input;
  }
}

}  // namespace flatcut::cli
