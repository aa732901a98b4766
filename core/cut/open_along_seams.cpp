#include "core/cut/open_along_seams.h"

#include <numeric>
#include <stdexcept>
#include <string>

#include "core/mesh/component_summary.h"
#include "core/mesh/union_find.h"

namespace flatcut {
namespace {

std::uint32_t corner_of(const MeshGraph& graph, std::uint32_t face, std::uint32_t vertex) {
  const auto& f = graph.faces[face];
  return 3 * face + (f[0] == vertex ? 0u : f[1] == vertex ? 1u : 2u);
}

}  // namespace

OpenedMesh open_along_seams(const MeshGraph& graph, const std::vector<bool>& seam_edge) {
  const auto face_count = static_cast<std::uint32_t>(graph.face_count());
  // Corners around a vertex stay one opened vertex where their faces meet across an uncut edge.
  UnionFind wedges(3 * face_count);
  UnionFind pieces(face_count);
  for (std::uint32_t e = 0; e < graph.edge_count(); ++e) {
    const auto [f, g] = graph.edge_faces[e];
    if (f == no_face || g == no_face || seam_edge[e]) continue;
    pieces.unite(f, g);
    for (std::uint32_t v : graph.edges[e]) wedges.unite(corner_of(graph, f, v), corner_of(graph, g, v));
  }

  OpenedMesh opened;
  opened.faces.resize(face_count);
  std::vector<std::uint32_t> opened_of_root(3 * face_count, UINT32_MAX);
  // Number opened vertices in order of their source vertex, so the result reads like the input: the
  // corners by source vertex, in corner order for each (a counting sort).
  std::vector<std::uint32_t> first_corner(graph.vertex_count() + 1, 0), corners(3 * face_count);
  for (const auto& face : graph.faces) {
    for (std::uint32_t v : face) ++first_corner[v + 1];
  }
  std::partial_sum(first_corner.begin(), first_corner.end(), first_corner.begin());
  for (std::uint32_t c = 0; c < 3 * face_count; ++c) corners[first_corner[graph.faces[c / 3][c % 3]]++] = c;
  for (std::uint32_t c : corners) {
    const std::uint32_t root = wedges.find(c);
    if (opened_of_root[root] == UINT32_MAX) {
      opened_of_root[root] = static_cast<std::uint32_t>(opened.source_vertex.size());
      opened.source_vertex.push_back(graph.faces[c / 3][c % 3]);
    }
    opened.faces[c / 3][c % 3] = opened_of_root[root];
  }

  std::vector<std::uint32_t> piece_of_root(face_count, UINT32_MAX);
  opened.piece.resize(face_count);
  for (std::uint32_t f = 0; f < face_count; ++f) {
    const std::uint32_t root = pieces.find(f);
    if (piece_of_root[root] == UINT32_MAX) {
      piece_of_root[root] = static_cast<std::uint32_t>(opened.pieces.size());
      opened.pieces.emplace_back();
    }
    opened.piece[f] = piece_of_root[root];
  }

  TriMesh& topology = opened.topology;
  topology.reserve(opened.source_vertex.size(), graph.edge_count() + 3 * face_count / 2, face_count);
  for (std::uint32_t source : opened.source_vertex) {
    const Vec3& p = graph.positions[source];
    topology.add_vertex(TriMesh::Point(p[0], p[1], p[2]));
  }
  for (std::uint32_t f = 0; f < face_count; ++f) {
    const auto& corners_of_f = opened.faces[f];
    if (!topology.add_face(OpenMesh::VertexHandle(static_cast<int>(corners_of_f[0])),
                           OpenMesh::VertexHandle(static_cast<int>(corners_of_f[1])),
                           OpenMesh::VertexHandle(static_cast<int>(corners_of_f[2])))
             .is_valid()) {
      throw std::logic_error("open_along_seams: face " + std::to_string(f) + " does not fit the opened mesh");
    }
  }
  opened.pieces = summarise_components(topology, opened.piece, opened.pieces.size());
  return opened;
}

}  // namespace flatcut
