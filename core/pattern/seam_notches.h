// Notches: the marks a sewer matches to join a seam's two sides evenly. Both sides of every seam get
// one at the seam's start, one every `spacing` along it, and one at its end, at the same arc length
// from the start on each side (up to the shorter side's length), so that the n-th notch of one side
// meets the n-th of the other. The sides' 2D lengths differ where the pattern stretches, so the last
// pair closes that difference between them.
#pragma once

#include <span>
#include <vector>

#include "core/cut/cut_graph.h"
#include "core/cut/open_along_seams.h"
#include "core/mesh/mesh_graph.h"
#include "core/mesh/vector_math.h"

namespace flatcut {

struct SideNotches {
  std::vector<double> arc_lengths;  // from the seam's start along this side: 0, spacing, ..., the side's length
  std::vector<Vec2> points;         // on the side, per arc length
  std::vector<Vec2> outward;        // unit normals out of the piece there (square to the side's course over
                                    // a few edges), to draw the mark into the allowance
  std::vector<std::uint32_t> piece;  // the piece of `opened` whose outline the point is on
};

struct SeamNotches {
  SideNotches left, right;  // as metrics' seam sides: left runs along the faces that run the seam's way;
                            // a side on the surface's boundary has none
};

// A spacing that would give a side more notches than this is widened to the side's length over it.
constexpr double max_notches_per_side = 1000;

// Per seam of `cut` (cut.seams' order), its notches on the pattern `uv` (per opened vertex). spacing 0
// (or less): the ends only.
std::vector<SeamNotches> seam_notches(const MeshGraph& graph, const CutGraph& cut, const OpenedMesh& opened,
                                      std::span<const Vec2> uv, double spacing);

}  // namespace flatcut
