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
  CutJobResult result{build_mesh(soup, options.intake), {}, {}, {}, {}, {}};
  result.graph = build_mesh_graph(result.intake.mesh);
  result.timings.load = milliseconds_since(start);

  auto stage = std::chrono::steady_clock::now();
  result.kappa = gaussian_curvature(result.graph, options.curvature);
  result.timings.curvature = milliseconds_since(stage);

  // Timed on its own for the report; the cut stage computes and updates its own maps.
  stage = std::chrono::steady_clock::now();
  std::vector<std::uint32_t> boundary;
  for (std::uint32_t v = 0; v < result.graph.vertex_count(); ++v) {
    if (result.graph.boundary_vertex[v]) boundary.push_back(v);
  }
  distance_map(result.graph, boundary, options.cut.map);
  result.timings.map = milliseconds_since(stage);

  stage = std::chrono::steady_clock::now();
  result.cut = find_cut_graph(result.graph, result.kappa, options.cut);
  result.opened = open_along_seams(result.graph, result.cut.seam_edge);
  result.timings.cut = milliseconds_since(stage);
  result.timings.total = milliseconds_since(start);
  return result;
}

}  // namespace flatcut
