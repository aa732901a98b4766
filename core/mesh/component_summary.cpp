#include "core/mesh/component_summary.h"

namespace flatcut {

std::vector<ComponentInfo> summarise_components(const TriMesh& mesh, const std::vector<std::uint32_t>& face_component,
                                                std::size_t piece_count) {
  std::vector<ComponentInfo> pieces(piece_count);
  auto piece_at = [&](OpenMesh::SmartHalfedgeHandle h) {
    auto face = h.face().is_valid() ? h.face() : h.opp().face();
    return face_component[static_cast<std::size_t>(face.idx())];
  };
  for (auto f : mesh.faces()) ++pieces[face_component[static_cast<std::size_t>(f.idx())]].faces;
  for (auto v : mesh.vertices()) ++pieces[piece_at(v.halfedge())].vertices;
  for (auto e : mesh.edges()) ++pieces[piece_at(e.h0())].edges;
  std::vector<bool> seen(mesh.n_halfedges(), false);
  for (auto h : mesh.halfedges()) {
    if (!h.is_boundary() || seen[static_cast<std::size_t>(h.idx())]) continue;
    ++pieces[piece_at(h)].boundary_loops;
    for (auto walk = h; !seen[static_cast<std::size_t>(walk.idx())]; walk = walk.next()) {
      seen[static_cast<std::size_t>(walk.idx())] = true;
    }
  }
  for (ComponentInfo& piece : pieces) {
    piece.euler_characteristic = std::int64_t{piece.vertices} - std::int64_t{piece.edges} + std::int64_t{piece.faces};
    piece.genus = (2 - piece.euler_characteristic - std::int64_t{piece.boundary_loops}) / 2;
  }
  return pieces;
}

}  // namespace flatcut
