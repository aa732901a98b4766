// Lays the flattened pieces out side by side at true scale: each piece turned so that its grain runs
// along y (the drawn grain line, and the marker's strip length, along which a woven fabric's warp
// runs), then placed left to right in piece order on y >= 0, with a gap between neighbours. A piece's
// grain is a 3D direction given for it (the `grain` parameter: the direction's image in each face,
// summed over the piece by area, is turned onto +y), or else its principal axis, the length of a
// sleeve or a panel, along which the grain of a garment piece usually runs.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include "core/cut/open_along_seams.h"
#include "core/flatten/spring_flattening.h"

namespace flatcut {

// A grain direction in 3D: for the piece that holds `face` (a mesh face: opened face k is mesh face k),
// or, without one, for every piece that no direction names by a face.
struct GrainDirection {
  std::optional<std::uint32_t> face;
  Vec3 direction{};
};

struct LayoutOptions {
  double gap_ratio = 0.05;  // gap between pieces, as a fraction of the largest piece's extent
  double min_gap = 0.0;     // and at least this (in the pattern's units): a seam allowance's cut lines apart
  // None: every piece by its principal axis. A piece named by several faces takes the first.
  std::vector<GrainDirection> grain;
};

// How a piece was turned.
struct PieceGrain {
  bool given = false;                 // by a grain direction; else by its principal axis
  std::optional<std::uint32_t> face;  // given for it by this mesh face
  Vec3 direction{};                   // given: the 3D direction
  // Given: the root mean square, over the piece's area (each face weighted by its area and by how much
  // of the direction lies in its plane), of the angle between the direction's image in the face and x.
  // 0 on a developable piece the direction crosses straight; larger where the surface turns it.
  double spread_degrees = 0.0;
  // Given but normal to the whole piece (no image to turn): laid by its principal axis, and this says so.
  bool normal_to_piece = false;
};

// Per piece of `opened`, the grain direction that applies to it: the first that names a face of it, or
// else the first for every piece; none: its principal axis.
std::vector<std::optional<GrainDirection>> piece_grain_directions(const OpenedMesh& opened, std::span<const GrainDirection> grain);

// uv: per opened vertex; moved rigidly per piece (rotations and translations only). positions: 3D per
// opened vertex (used for given grain directions). Returns each piece's grain.
std::vector<PieceGrain> lay_out_pieces(const OpenedMesh& opened, std::span<const Vec3> positions, std::vector<Vec2>& uv,
                                       const LayoutOptions& options = {});

}  // namespace flatcut
