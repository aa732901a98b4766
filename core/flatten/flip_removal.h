// Untangling the flipped triangles of a piece's layout in place: the vertices within a few rings of
// them freed, the rest held, and moved by untangle_foldovers (foldover_untangling.h).
#pragma once

#include <array>
#include <span>

#include "core/flatten/piece_layout.h"

namespace flatcut::flattening {

// The rings double until no triangle is flipped; false, with the layout as it was, once they would free
// more than half of the piece and flips remain (then Tutte's embedding is the way out). rest: the
// layout's rest_triangles().
bool untangle_in_place(PieceLayout& layout, std::span<const std::array<Vec2, 3>> rest);

}  // namespace flatcut::flattening
