// Lays the flattened pieces out side by side at true scale: each piece turned so that its principal
// axis runs along x (a stable orientation for cutting tables and plotters), then placed left to right
// in piece order on y >= 0, with a gap between neighbours.
#pragma once

#include <vector>

#include "core/cut/open_along_seams.h"
#include "core/flatten/spring_flattening.h"

namespace flatcut {

struct LayoutOptions {
  double gap_ratio = 0.05;  // gap between pieces, as a fraction of the largest piece's extent
  double min_gap = 0.0;     // and at least this (in the pattern's units): a seam allowance's cut lines apart
};

// uv: per opened vertex; moved rigidly per piece (rotations and translations only).
void lay_out_pieces(const OpenedMesh& opened, std::vector<Vec2>& uv, const LayoutOptions& options = {});

}  // namespace flatcut
