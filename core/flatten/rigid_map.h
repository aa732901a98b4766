// The strain strategy's flattening of each piece between its rounds of cuts: a fast map that shows where
// the surface must stretch, not yet the final pattern. A piece starts from its conformal map in the
// first round (conformal_map.h; Tutte's embedding if that fails), and from its last layout carried over
// after it is cut; then as-rigid-as-possible steps (unfolding.h), all on one factorisation of the piece's
// cotangent Laplacian.
#pragma once

#include <optional>
#include <span>

#include "core/flatten/spring_flattening.h"

namespace flatcut {

// start: empty, or a layout per opened vertex to continue from; settled: per piece (may be shorter or
// empty), a report to keep with the piece's layout in `start` unchanged. The reports count the steps
// and any failed factorisation; none is `converged` (the spring relaxation decides that).
// Deterministic.
Flattening map_pieces_rigidly(const OpenedMesh& opened, std::span<const Vec3> positions, int iterations,
                              double relative_tolerance,
                              std::span<const Vec2> start = {},
                              std::span<const std::optional<PieceFlattening>> settled = {});

}  // namespace flatcut
