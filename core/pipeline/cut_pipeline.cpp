#include "core/pipeline/cut_pipeline.h"

#include <chrono>

namespace flatcut {
namespace {

double milliseconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::vector<PlacedSeam> place_seams(const PolygonSoup& soup, const SurfaceMesh& mesh, const MeshGraph& graph,
                                    const CutJobOptions& options) {
  std::vector<PlacedSeam> placed = place_given_seams(mesh, graph, options.given_seams, soup.vertex_count());
  if (options.earlier && options.seams_from != SeamsFrom::result) {
    throw Error(ErrorCode::invalid_parameter, "seams_result: it needs seams_from=result", {.parameter = "seams_result"});
  }
  if (options.seams_from == SeamsFrom::result && !options.earlier) {
    throw Error(ErrorCode::invalid_parameter, "seams_from: result needs the earlier result (seams_result: its job id on the "
                                              "service, its result document's file for the CLI)", {.parameter = "seams_from"});
  }
  std::vector<PlacedSeam> more = options.seams_from == SeamsFrom::result
                                     ? place_earlier_seams(mesh, graph, *options.earlier, soup.vertex_count())
                                     : file_seams(soup, mesh, graph, options.seams_from);
  placed.insert(placed.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
  return placed;
}

std::vector<bool> place_forbidden(const PolygonSoup& soup, const SurfaceMesh& mesh, const MeshGraph& graph,
                                  const CutJobOptions& options) {
  if (options.forbidden.empty()) return {};
  return forbidden_vertices(mesh, graph, options.forbidden, soup.vertex_count(), soup.polygon_count());
}

std::optional<MeshMirror> place_symmetry(const SurfaceMesh& mesh, const MeshGraph& graph, const CutJobOptions& options) {
  if (!options.symmetry) return std::nullopt;
  return mirror_mesh(mesh, graph, *options.symmetry);
}

IntakeOptions intake_options(const CutJobOptions& options) {
  IntakeOptions intake = options.intake;
  intake.pair_by_texture = intake.pair_by_texture || options.seams_from == SeamsFrom::uv;
  return intake;
}

CutJobResult run_cut_job(const PolygonSoup& soup, const CutJobOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CutJobResult result{build_mesh(soup, intake_options(options)), {}, {}, {}, {}, {}, {}, {}};
  result.graph = build_mesh_graph(result.intake.mesh);
  result.given = place_seams(soup, result.intake.mesh, result.graph, options);
  std::vector<bool> forbidden = place_forbidden(soup, result.intake.mesh, result.graph, options);
  result.mirror = place_symmetry(result.intake.mesh, result.graph, options);
  result.timings.load = milliseconds_since(start);

  auto stage = std::chrono::steady_clock::now();
  result.kappa = gaussian_curvature(result.graph, options.curvature);
  result.timings.curvature = milliseconds_since(stage);

  stage = std::chrono::steady_clock::now();
  result.cut = find_cut_graph(result.graph, result.kappa, options.cut, result.given, std::move(forbidden),
                              result.mirror ? &*result.mirror : nullptr);
  result.timings.map = result.cut.map_ms;
  result.opened = open_along_seams(result.graph, result.cut.seam_edge);
  result.timings.cut = milliseconds_since(stage);
  result.timings.total = milliseconds_since(start);
  return result;
}

}  // namespace flatcut
