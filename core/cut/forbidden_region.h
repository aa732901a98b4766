// Regions the designer keeps whole (the `forbidden` parameter): input faces, input vertices, or the
// surface inside balls, through which no cut flatcut chooses may pass (CutGraph::forbidden). The given
// seams may still cross them: the designer's own cuts are theirs to place.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/mesh/mesh_graph.h"
#include "core/mesh/surface_mesh.h"

namespace flatcut {

struct IdRange {
  std::uint64_t first = 0;
  std::uint64_t last = 0;  // inclusive
};

struct ForbiddenBall {
  Vec3 centre{};
  double radius = 0.0;
};

struct ForbiddenRegion {
  std::vector<IdRange> faces;     // input face ids (a polygon's every triangle)
  std::vector<IdRange> vertices;  // input vertex ids (every copy the intake made of one)
  std::vector<ForbiddenBall> balls;
  bool empty() const { return faces.empty() && vertices.empty() && balls.empty(); }
};

// Per vertex of `mesh` (whose graph is `graph`): whether it is in the region, a corner of one of its
// faces, a copy of one of its vertices, or within a ball's radius of its centre (3D distance). A face
// the intake dropped (degenerate, a duplicate) adds nothing. Throws Error(invalid_parameter) naming the
// item, for an id that the input does not have, or a ball with no vertex of the mesh inside.
std::vector<bool> forbidden_vertices(const SurfaceMesh& mesh, const MeshGraph& graph, const ForbiddenRegion& region,
                                     std::size_t input_vertices, std::size_t input_faces);

}  // namespace flatcut
