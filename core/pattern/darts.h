// Darts: cuts that end inside a piece. A seam end that no other cut and no outline meets is an apex;
// the cut runs from it to its mouth (the first vertex where the cut branches or meets the outline),
// and in the pattern the piece opens there into a wedge whose two legs are the cut's two sides. A
// sewer closes a dart by sewing its legs together, so they are reported with the wedge's opening and
// depth.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/cut/cut_graph.h"
#include "core/cut/open_along_seams.h"
#include "core/mesh/mesh_graph.h"
#include "core/mesh/vector_math.h"

namespace flatcut {

struct Dart {
  std::size_t seam = 0;     // the seam (in the cut's order) whose end is the apex
  std::uint32_t apex = 0;   // mesh vertex
  std::uint32_t mouth = 0;  // mesh vertex where the legs end
  double left = 0.0;        // the legs' 2D lengths: along the faces left of apex -> mouth, and right
  double right = 0.0;
  double opening_degrees = 0.0;  // the angle at the apex between the legs' ends, in the pattern
  double depth = 0.0;            // from the apex to the midpoint of the legs' ends, in the pattern
};

// The darts of a pattern: uv per opened vertex of `opened`, the mesh opened along `cut`. In the order
// of their apexes' vertex ids.
std::vector<Dart> find_darts(const MeshGraph& graph, const CutGraph& cut, const OpenedMesh& opened, std::span<const Vec2> uv);

}  // namespace flatcut
