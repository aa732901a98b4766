#include "core/flatten/placement.h"

namespace flatcut::flattening {

void place_triangles(PieceLayout& layout, SpringRelaxation& relaxation, const FlatteningOptions& options) {
  const TriMesh& mesh = layout.opened().topology;
  const std::vector<Placement>& placement = layout.placement();
  const auto first = layout.opened().faces[placement[0].face];
  std::vector<Vec2>& uv = layout.uv;
  uv[0] = {0.0, 0.0};
  uv[1] = {distance(layout.position(first[0]), layout.position(first[1])), 0.0};
  uv[2] = apex_left_of(uv[0], uv[1], distance(layout.position(first[0]), layout.position(first[2])),
                       distance(layout.position(first[1]), layout.position(first[2])));
  std::uint32_t placed_vertices = 3;
  layout.mark_placed(placement[0].face);
  std::size_t next_relaxation = 64;
  for (std::size_t k = 1; k < placement.size(); ++k) {
    // The face's edge b -> a is shared with a placed face; its far corner c follows.
    const OpenMesh::HalfedgeHandle across = placement[k].across;
    const auto b = static_cast<std::uint32_t>(mesh.from_vertex_handle(across).idx());
    const auto a = static_cast<std::uint32_t>(mesh.to_vertex_handle(across).idx());
    const auto c = static_cast<std::uint32_t>(mesh.to_vertex_handle(mesh.next_halfedge_handle(across)).idx());
    if (layout.local(c) == placed_vertices) {  // not placed yet: the next local id (PieceLayout's numbering)
      uv[placed_vertices++] = apex_left_of(uv[layout.local(b)], uv[layout.local(a)], distance(layout.position(b), layout.position(c)),
                                           distance(layout.position(a), layout.position(c)));
    }
    layout.mark_placed(placement[k].face);
    const std::size_t placed_faces = layout.placed_order().size();
    if (placed_faces >= next_relaxation && placed_faces < layout.piece_faces().size() &&
        placed_vertices < options.max_partial_vertices) {
      relaxation.set_springs(relaxation.springs_of(layout.placed_order()), placed_vertices);
      PieceFlattening partial;
      relaxation.relax(partial, options.partial_iterations);
      next_relaxation = 2 * placed_faces;
    }
  }
}

}  // namespace flatcut::flattening
