// Strain of a pattern against its surface, as the strain strategy bounds it: per face, the singular
// values s1 >= s2 of the map from the 3D triangle (laid flat) to its 2D triangle, and
//   strain = max(s1 - 1, 1 - s2),
// the most any direction in the face is stretched or shrunk (0 for an isometry, 0.05 for 5 %). A flipped
// face has s2 < 0 (its determinant's sign), so its strain exceeds 1. Per piece, the strain that holds
// on a share of its area (the quantile, so that one sliver triangle does not decide), the largest, and
// the share of its area over a bound.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "core/cut/open_along_seams.h"
#include "core/mesh/vector_math.h"

namespace flatcut {

// positions: 3D per opened vertex; uv: 2D per opened vertex. Per face; a face of no 3D area gets 0.
std::vector<double> face_strain(const OpenedMesh& opened, std::span<const Vec3> positions, std::span<const Vec2> uv);

struct PieceStrain {
  double at_quantile = 0.0;     // the smallest strain that the faces of `quantile` of the area stay within
  double largest = 0.0;
  double share_over_bound = 0.0;  // of the piece's 3D area, in faces whose strain exceeds the bound
  double area = 0.0;              // the piece's 3D area
};

// A woven fabric's strain along its grain (warp) and across it (weft), per face: the stretch s of the
// face's map along the grain's fibre, strain |s - 1|, and the same for the fibre square to it in the
// face. grains: per piece, the 3D direction of its grain (its part in each face's plane is the fibre),
// or none for the piece's principal axis in `uv` (the fibre the map sends onto it). A face the grain
// stands normal to, or of no area, gets its face_strain() for both; a flipped face gets 2.
struct FabricStrain {
  std::vector<double> warp, weft;
};
FabricStrain fabric_strain(const OpenedMesh& opened, std::span<const Vec3> positions, std::span<const Vec2> uv,
                           std::span<const std::optional<Vec3>> grains);

// strain: per face (face_strain()). quantile in (0, 1].
std::vector<PieceStrain> piece_strain(const OpenedMesh& opened, std::span<const Vec3> positions,
                                      std::span<const double> strain, double quantile, double bound);

}  // namespace flatcut
