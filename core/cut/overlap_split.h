// Splitting pieces that overlap themselves. A pattern with no flipped triangle can still lay a flap of
// a piece over another part of the same piece (the cut's flaps swing round as they relax), and such a
// piece cannot be cut from one sheet of cloth. The split is a seam across the piece, from its rim to
// its rim, that separates two overlapping layers by the shortest cut: both layers are first extended
// to the rim (by the fewest faces), and the cut is then the shortest path along the piece's edges
// between the two stretches of rim that lie between them (the minimum cut between them, by planar
// duality), so both halves stay disks. Not in the paper, whose flattening stops at no flipped triangle.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "core/cut/cut_graph.h"
#include "core/cut/open_along_seams.h"
#include "core/mesh/mesh_graph.h"
#include "core/mesh/vector_math.h"

namespace flatcut {

// Splits the pieces of `opened` that overlap themselves in `uv`, each once, between the largest pair of
// its overlapping layers that can be parted (a few are tried): adds the seam (reason `overlap`), at
// most `budget` of them, and returns how many. A layer is a region of overlapping faces joined across
// uncut edges that lies in one sheet of the pattern (faces that overlap each other are told apart by
// colouring the overlap pairs). A pair is left as it is when its layers cannot both reach the rim
// apart, meet the rim alternately, or a part would keep too few faces (32, and a hundredth of the
// piece's) or less 3D area than min_part_area, or when every cut between them passes the cut's
// forbidden region. split_piece: per piece, whether it may be split; empty: every one.
std::size_t add_overlap_cuts(const MeshGraph& graph, const OpenedMesh& opened, std::span<const Vec2> uv, CutGraph& cut,
                             std::size_t budget, double min_part_area = 0.0, const std::vector<bool>& split_piece = {});

}  // namespace flatcut
