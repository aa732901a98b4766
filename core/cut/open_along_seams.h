// Opens a mesh along its seams: every seam vertex gets one copy per wedge of faces between two seam (or
// boundary) edges, so that each piece becomes a mesh of its own whose boundary runs along both sides of
// each seam. Face k of the opened mesh is face k of the input.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/mesh/mesh_graph.h"
#include "core/mesh/surface_mesh.h"

namespace flatcut {

struct OpenedMesh {
  std::vector<std::array<std::uint32_t, 3>> faces;  // per input face: its opened vertices, same orientation
  std::vector<std::uint32_t> source_vertex;         // per opened vertex: the mesh vertex it copies
  std::vector<std::uint32_t> piece;                 // per face: its piece (faces joined across uncut edges)
  std::vector<ComponentInfo> pieces;                // per piece: V, E, F, boundary loops, chi, genus
  TriMesh topology;                                 // the opened mesh itself
};

// seam_edge: per edge of `graph`, whether it is cut. Boundary edges are open already.
OpenedMesh open_along_seams(const MeshGraph& graph, const std::vector<bool>& seam_edge);

// Face f's opened copy of mesh vertex v, which must be one of its corners.
inline std::uint32_t opened_copy(const OpenedMesh& opened, std::uint32_t f, std::uint32_t v) {
  const auto& corners = opened.faces[f];
  for (std::uint32_t c : corners) {
    if (opened.source_vertex[c] == v) return c;
  }
  return corners[0];  // not a corner: the caller's bug
}

}  // namespace flatcut
