// The free space around a flattened piece, triangulated: the scaffold of Jiang, Schaefer and Zorin,
// "Simplicial complex augmentation framework for bijective maps" (ACM TOG 36(6), 2017). The region
// between the piece's outline and a frame around it is covered by triangles: CGAL's constrained
// Delaunay triangulation with the outline's edges as constraints, refined inside the free space to
// triangles of 20 degrees and more (Steiner points off the outline only, so the outline keeps the
// piece's own vertices). A relaxation that keeps these triangles from flipping, as it keeps the piece's
// own, keeps the outline from crossing itself, so a piece laid out without overlap stays without.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/mesh/vector_math.h"

namespace flatcut {

struct Scaffold {
  // The scaffold's own vertices, numbered after the piece's (uv.size() + k): first the Steiner points
  // (free to move with the piece), then the frame's (held).
  std::vector<Vec2> points;
  std::size_t steiner_points = 0;
  // Counter-clockwise triangles of outline vertices and the scaffold's own.
  std::vector<std::array<std::uint32_t, 3>> faces;
};

// The scaffold of the layout `uv` whose outline is the closed loop `outline` (vertex ids into uv, either
// way round) and whose inside holds the point `inside`, within a frame three times the outline's extent
// (five points a side, as Jiang et al.'s). nullopt when the outline crosses or touches itself: then
// there is no free space to triangulate.
std::optional<Scaffold> scaffold_around(std::span<const Vec2> uv, std::span<const std::uint32_t> outline, const Vec2& inside);

// Whether the closed loop `outline` (ids into uv) neither crosses nor touches itself: the check alone,
// without the scaffold's refinement.
bool outline_is_simple(std::span<const Vec2> uv, std::span<const std::uint32_t> outline);

}  // namespace flatcut
