// The first step of the energy model (paper section 4.3, after Wang, Smith and Yuen, CAD 34(11), 2002):
// a piece's triangles laid into the plane one by one, in the placement's order (PieceLayout), each new
// corner where its two 3D edge lengths put it, on the side that keeps the face counter-clockwise. As in
// the energy model, the partial spring system is relaxed as it grows (whenever the placed faces have
// doubled, up to FlatteningOptions::max_partial_vertices), so that the front carries no accumulated
// strain when it closes.
#pragma once

#include "core/flatten/piece_layout.h"
#include "core/flatten/spring_relaxation.h"

namespace flatcut::flattening {

// Places every face of the piece into layout.uv, relaxing the partial systems with `relaxation`.
void place_triangles(PieceLayout& layout, SpringRelaxation& relaxation, const FlatteningOptions& options);

}  // namespace flatcut::flattening
