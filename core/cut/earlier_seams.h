// The seams of an earlier result (seams_from=result): a mesh edited since, with the same connectivity
// and its vertices moved, is cut along them again, so that it comes out in the same pieces, flattened
// anew.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/cut/given_seams.h"
#include "core/mesh/mesh_graph.h"
#include "core/mesh/surface_mesh.h"

namespace flatcut {

struct EarlierSeams {
  std::vector<GivenSeam> paths;                         // by input vertex ids, in the earlier result's order
  std::vector<std::array<std::uint64_t, 3>> triangles;  // the earlier mesh's, by input vertex ids
};

// The earlier seams placed on `mesh` (whose graph is `graph`) as given seams are, once its triangles
// are found to be the earlier ones (each as a set of three input vertex ids, whichever way round).
// Throws Error(invalid_parameter) "seams_result: ..." saying how the connectivity differs: the counts
// of triangles, or the first triangle of the mesh the earlier result does not have.
std::vector<PlacedSeam> place_earlier_seams(const SurfaceMesh& mesh, const MeshGraph& graph, const EarlierSeams& earlier,
                                            std::size_t input_vertices);

}  // namespace flatcut
