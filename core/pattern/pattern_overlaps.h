// Where a pattern overlaps itself: pairs of faces of one piece whose interiors overlap in the plane
// though they share no vertex (a flap laid over another part of its piece, which no flipped triangle
// does not rule out), and how much area they share.
#pragma once

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/cut/open_along_seams.h"
#include "core/mesh/vector_math.h"

namespace flatcut {

// The pairs (f, g), f < g, of faces of one piece that share no vertex and whose interiors overlap in
// `uv` (2D per opened vertex, every face counter-clockwise), in order.
std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapping_face_pairs(const OpenedMesh& opened, std::span<const Vec2> uv);

// Per face: whether it is in one of overlapping_face_pairs().
std::vector<bool> overlapping_faces(const OpenedMesh& opened, std::span<const Vec2> uv);

// The area that each pair shares (the intersection of its two triangles), summed over `pairs`.
double shared_area(const OpenedMesh& opened, std::span<const Vec2> uv,
                   std::span<const std::pair<std::uint32_t, std::uint32_t>> pairs);

// The metric overlap_share: the area shared by overlapping_face_pairs() over the pattern's area (the
// sum of |A_2D| over faces); 0 for a pattern of no area.
double overlap_share(const OpenedMesh& opened, std::span<const Vec2> uv);

}  // namespace flatcut
