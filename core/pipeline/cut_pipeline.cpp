#include "core/pipeline/cut_pipeline.h"

#include <chrono>

namespace flatcut {
namespace {

double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

CutJobResult run_cut_job(const PolygonSoup& soup, const CutJobOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CutJobResult result{build_mesh(soup, options.intake), {}, {}, {}, {}, {}, {}};
  result.graph = build_mesh_graph(result.intake.mesh);
  result.given = place_given_seams(result.intake.mesh, result.graph, options.given_seams, soup.vertex_count());
  result.timings.load = milliseconds_since(start);

  auto stage = std::chrono::steady_clock::now();
  result.kappa = gaussian_curvature(result.graph, options.curvature);
  result.timings.curvature = milliseconds_since(stage);

  stage = std::chrono::steady_clock::now();
  result.cut = find_cut_graph(result.graph, result.kappa, options.cut, result.given);
  result.timings.map = result.cut.map_ms;
  result.opened = open_along_seams(result.graph, result.cut.seam_edge);
  result.timings.cut = milliseconds_since(stage);
  result.timings.total = milliseconds_since(start);
  return result;
}

}  // namespace flatcut
