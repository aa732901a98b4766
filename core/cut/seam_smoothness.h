// Issue 23's smoothness figure of a seam, a proxy anyone can recompute from a result: the seam's 3D
// polyline length over the length of the same polyline after `rounds` rounds in which every interior
// point moves halfway to the midpoint of its two neighbours (both ends fixed, a closed seam's too: its
// first and last point are the same vertex). 1 for a straight seam or a smooth curve, larger where a
// seam runs in stair steps along mesh edges: each round pulls a zigzag's corners in, while a smooth
// curve's points barely move.
#pragma once

#include <span>
#include <vector>

#include "core/cut/cut_graph.h"
#include "core/mesh/mesh_graph.h"
#include "core/mesh/vector_math.h"

namespace flatcut {

constexpr int smoothness_rounds = 10;

// 1 for a polyline of fewer than three points or of no length.
double polyline_smoothness(std::span<const Vec3> points, int rounds = smoothness_rounds);

// Per seam of `cut`, polyline_smoothness of its vertices' positions.
std::vector<double> seam_smoothness(const MeshGraph& graph, const CutGraph& cut);

// The seams' smoothness weighted by their 3D lengths; 1 without seams.
double mean_smoothness(const MeshGraph& graph, const CutGraph& cut, std::span<const double> smoothness);

}  // namespace flatcut
