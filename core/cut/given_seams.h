// Seams the user gives (the `seams` parameter): paths through the input's vertices, named by their ids
// (as the result numbers them) or by 3D points, which become seams of reason `user` before any seam
// flatcut chooses itself, so that its own cuts (disks, curvature, strain, flips) build on them.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/mesh/mesh_graph.h"
#include "core/mesh/surface_mesh.h"

namespace flatcut {

// One point of a given seam: an input vertex id, or else a 3D point, which stands for the mesh vertex
// nearest to it.
struct GivenSeamPoint {
  std::optional<std::uint64_t> vertex;
  Vec3 point{};
};

// A path in order; a closed path ends where it starts.
using GivenSeam = std::vector<GivenSeamPoint>;

// A given seam placed on the mesh: mesh vertices, consecutive ones joined by an edge.
struct PlacedSeam {
  std::vector<std::uint32_t> vertices;
  // Consecutive points that were not neighbours on the mesh, joined by the shortest edge path.
  std::size_t joined_gaps = 0;
  bool from_file = false;  // a panel boundary of the file (file_seams.h), not the user's own seam
};

// Places every seam on `mesh` (whose graph is `graph`). A point is snapped to its nearest mesh vertex;
// an input vertex the intake split stands for the copy that continues the path. Consecutive points
// that are not neighbours are joined by the shortest edge path between them.
// Throws Error(invalid_parameter) naming the path and the point, both from 0, for: an id that is not a
// vertex of the input, or of no face the mesh kept; a point farther from every vertex than the mesh's
// longest edge (off the surface); two points on different pieces of the mesh; a path of one point;
// gaps whose joining searches, together, take more than 64 times the mesh's vertices off their heaps.
std::vector<PlacedSeam> place_given_seams(const SurfaceMesh& mesh, const MeshGraph& graph, std::span<const GivenSeam> seams,
                                          std::size_t input_vertices);

}  // namespace flatcut
