// Topological summary of each connected piece of a triangle mesh.
#pragma once

#include <cstdint>
#include <vector>

#include "core/mesh/surface_mesh.h"

namespace flatcut {

// face_component[f]: piece of face f, in 0..piece_count-1. Counts V, E, F and boundary loops per piece
// and derives chi = V - E + F and genus = (2 - chi - loops) / 2 (meaningful for manifold, orientable
// pieces, which the intake guarantees).
std::vector<ComponentInfo> summarise_components(const TriMesh& mesh, const std::vector<std::uint32_t>& face_component,
                                                std::size_t piece_count);

}  // namespace flatcut
