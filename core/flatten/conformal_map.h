// The least squares conformal map of a piece (Lévy, Petitjean, Ray and Maillot 2002, "Least squares
// conformal maps for automatic texture atlas generation"): the layout that makes every triangle as
// nearly a similarity of its flat copy as one sparse solve can, with a free boundary. Per face, with
// its flat corners z_k = x_k + i y_k and its layout w_k = u_k + i v_k, the energy is
//   |sum_k W_k w_k|^2 / (2 A),  W_k = z_{k+2} - z_{k+1},
// which is 0 exactly when the face's map is a similarity that keeps its orientation. Two boundary
// vertices are held (far apart, at their 3D distance) to fix the similarity the energy does not see,
// and the result is scaled to the piece's 3D area. The strain strategy's first flattening of a piece:
// it shows where the surface must stretch without the placement's triangle-by-triangle unfolding.
#pragma once

#include "core/flatten/piece_layout.h"

namespace flatcut::flattening {

// Sets layout.uv to the piece's conformal map, counter-clockwise, of the piece's 3D area. False, with
// the layout unchanged, if its system could not be factorised or the piece has no boundary.
bool conformal_map(PieceLayout& layout);

}  // namespace flatcut::flattening
