#include "core/pattern/darts.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/mesh/vector_math.h"

namespace flatcut {

std::vector<Dart> find_darts(const MeshGraph& graph, const CutGraph& cut, const OpenedMesh& opened, std::span<const Vec2> uv) {
  std::vector<std::uint32_t> cut_degree(graph.vertex_count(), 0);
  for (std::uint32_t e = 0; e < graph.edge_count(); ++e) {
    if (!cut.seam_edge[e]) continue;
    ++cut_degree[graph.edges[e][0]];
    ++cut_degree[graph.edges[e][1]];
  }
  const auto copy_in = [&](std::uint32_t f, std::uint32_t v) { return opened_copy(opened, f, v); };
  // The face of edge e that runs a -> b (left of it), and the other.
  const auto faces_of = [&](std::uint32_t e, std::uint32_t a, std::uint32_t b) {
    auto [f, g] = graph.edge_faces[e];
    const auto& c = graph.faces[f];
    const std::size_t at = static_cast<std::size_t>(std::find(c.begin(), c.end(), a) - c.begin());
    if (c[(at + 1) % 3] != b) std::swap(f, g);
    return std::pair{f, g};
  };
  std::vector<Dart> darts;
  for (std::uint32_t apex = 0; apex < graph.vertex_count(); ++apex) {
    if (cut_degree[apex] != 1 || graph.boundary_vertex[apex]) continue;
    Dart dart;
    dart.apex = apex;
    Vec2 apex_point{};  // its one copy: a vertex with one cut edge is one wedge
    std::uint32_t from = apex, at = apex, last_edge = no_edge;
    do {  // along the cut to its first branch or the outline
      const auto neighbours = graph.neighbours(at);
      const auto edges = graph.neighbour_edges(at);
      std::size_t next = 0;
      while (!cut.seam_edge[edges[next]] || edges[next] == last_edge) ++next;
      from = at;
      at = neighbours[next];
      last_edge = edges[next];
      const auto [left, right] = faces_of(last_edge, from, at);
      if (from == apex) apex_point = uv[copy_in(left, apex)];
      dart.left += distance(uv[copy_in(left, from)], uv[copy_in(left, at)]);
      dart.right += distance(uv[copy_in(right, from)], uv[copy_in(right, at)]);
    } while (cut_degree[at] == 2 && !graph.boundary_vertex[at]);
    dart.mouth = at;
    const auto [left, right] = faces_of(last_edge, from, at);
    const Vec2& end_left = uv[copy_in(left, at)];
    const Vec2& end_right = uv[copy_in(right, at)];
    const Vec2 to_left{end_left[0] - apex_point[0], end_left[1] - apex_point[1]};
    const Vec2 to_right{end_right[0] - apex_point[0], end_right[1] - apex_point[1]};
    const double lengths = std::sqrt(to_left[0] * to_left[0] + to_left[1] * to_left[1]) *
                           std::sqrt(to_right[0] * to_right[0] + to_right[1] * to_right[1]);
    if (lengths > 0.0) {
      const double cosine = std::clamp((to_left[0] * to_right[0] + to_left[1] * to_right[1]) / lengths, -1.0, 1.0);
      dart.opening_degrees = std::acos(cosine) * 180.0 / std::numbers::pi;
    }
    const Vec2 middle{0.5 * (end_left[0] + end_right[0]), 0.5 * (end_left[1] + end_right[1])};
    dart.depth = distance(apex_point, middle);
    for (std::size_t s = 0; s < cut.seams.size(); ++s) {
      const auto& path = cut.seams[s].vertices;
      if (path.front() == apex || path.back() == apex) {
        dart.seam = s;
        break;
      }
    }
    darts.push_back(dart);
  }
  return darts;
}

}  // namespace flatcut
