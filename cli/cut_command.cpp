#include "cli/cut_command.h"

#include <chrono>
#include <fstream>
#include <iostream>
#include <string_view>

#include "cli/cut_arguments.h"
#include "cli/exit_codes.h"
#include "cli/mesh_arguments.h"
#include "core/io/mesh_reader.h"
#include "core/pipeline/cut_pipeline.h"
#include "server/codec/report_json.h"
#include "server/codec/result_json.h"

namespace flatcut::cli {

const char* const cut_help =
    "usage: flatcut cut MESH -o RESULT.json [options]\n"
    "Finds the seams of MESH (Wang et al.: cuts from the boundary through every vertex of high Gaussian\n"
    "curvature, plus the cuts that make every piece a topological disk), opens the mesh along them and\n"
    "writes the result document (format flatcut.result/1). A summary goes to standard error.\n"
    "options:\n"
    "  -o, --output FILE   where to write the result document ('-' for standard output; required)\n";

int run_cut(std::span<char*> args) {
  MeshArguments mesh;
  CutJobOptions options;
  std::string output;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view arg = args[i];
    if (arg == "-o" || arg == "--output") {
      if (i + 1 >= args.size()) throw UsageError(std::string(arg) + " needs a file");
      output = args[++i];
    } else if (parse_mesh_option(args, i, mesh) || parse_cut_option(args, i, options.cut)) {
    } else if (arg.starts_with("-")) {
      throw UsageError("unknown option " + std::string(arg));
    } else if (mesh.path.empty()) {
      mesh.path = arg;
    } else {
      throw UsageError("cut takes one MESH, got a second: " + std::string(arg));
    }
  }
  if (mesh.path.empty()) throw UsageError("cut needs a MESH file");
  if (output.empty()) throw UsageError("cut needs -o RESULT.json");
  options.intake = mesh.intake;

  try {
    const auto start = std::chrono::steady_clock::now();
    const PolygonSoup soup = read_mesh_file(mesh.path, mesh.format, mesh.limits());
    const double read_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    CutJobResult result = run_cut_job(soup, options);
    result.timings.load += read_ms;
    result.timings.total += read_ms;
    const nlohmann::json document = cut_result_json(result, options);
    if (output == "-") {
      std::cout << document.dump() << '\n';
    } else {
      std::ofstream file(output);
      file << document.dump() << '\n';
      if (!file) {
        std::cerr << "flatcut: cannot write " << output << '\n';
        return exit_bad_input;
      }
    }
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
