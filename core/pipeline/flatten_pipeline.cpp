#include "core/pipeline/flatten_pipeline.h"

#include <chrono>

namespace flatcut {

const char* to_string(CutStrategy strategy) {
  switch (strategy) {
    case CutStrategy::curvature: return "curvature";
    case CutStrategy::flips: return "flips";
    case CutStrategy::automatic: return "auto";
  }
  return "unknown";
}

std::optional<CutStrategy> parse_cut_strategy(std::string_view name) {
  if (name == "curvature") return CutStrategy::curvature;
  if (name == "flips") return CutStrategy::flips;
  if (name == "auto") return CutStrategy::automatic;
  return std::nullopt;
}

FlattenJobResult run_flatten_job(const PolygonSoup& soup, const FlattenJobOptions& options) {
  CutJobOptions cut_options = options.cut;
  cut_options.cut.curvature_cuts = options.strategy != CutStrategy::flips;
  FlattenJobResult result;
  result.cut = run_cut_job(soup, cut_options);
  const auto start = std::chrono::steady_clock::now();
  const MeshGraph& graph = result.cut.graph;
  for (;;) {
    const OpenedMesh& opened = result.cut.opened;
    result.positions.clear();
    for (std::uint32_t v : opened.source_vertex) result.positions.push_back(graph.positions[v]);
    result.flattening = flatten_pieces(opened, result.positions, options.flattening);
    result.metrics = measure_pattern(graph, result.cut.cut, opened, result.positions, result.flattening.uv);
    const bool flip_cuts_wanted = options.strategy != CutStrategy::curvature;
    if (!flip_cuts_wanted || result.metrics.flipped_triangles == 0 ||
        result.flip_cuts >= static_cast<std::size_t>(options.max_flip_cuts)) {
      break;
    }
    std::vector<std::uint32_t> flipped_vertices;
    for (std::size_t f = 0; f < opened.faces.size(); ++f) {
      if (!result.metrics.face_flipped[f]) continue;
      for (std::uint32_t v : graph.faces[f]) flipped_vertices.push_back(v);
    }
    if (!add_cut_from_nearest(graph, result.cut.cut, flipped_vertices, options.cut.cut.map)) break;
    ++result.flip_cuts;
    result.cut.opened = open_along_seams(graph, result.cut.cut.seam_edge);
  }
  lay_out_pieces(result.cut.opened, result.flattening.uv, options.layout);
  result.flatten_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  result.cut.timings.total += result.flatten_ms;
  return result;
}

}  // namespace flatcut
