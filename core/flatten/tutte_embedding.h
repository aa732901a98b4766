// Tutte's embedding of a piece (a disk): the boundary loop on a circle, every interior vertex at the
// average of its neighbours. For a disk this places every triangle with the same orientation (Floater
// 1997), the start a flip-free relaxation keeps when a fold cannot be untangled in place.
#pragma once

#include "core/flatten/piece_layout.h"

namespace flatcut::flattening {

// The boundary loop on a circle of the same perimeter (spaced by 3D arc length), counter-clockwise.
// False, with the layout unchanged, if the interior's system could not be factorised.
bool embed_in_circle(PieceLayout& layout);

}  // namespace flatcut::flattening
