// What a planar relaxation needs of each face, fixed by its rest triangle (the 3D triangle laid flat):
// the map from the rest triangle to the face's planar one is J = sum over corners k of uv_k (x) G_k,
// so J(s, c) = sum_k uv_k[s] * gradient[k][c]. Shared by the relaxations that measure each face
// against its rest shape (symmetric_dirichlet, foldover_untangling).
#pragma once

#include <array>

#include "core/mesh/vector_math.h"

namespace flatcut {

struct FaceFrame {
  std::array<std::array<double, 2>, 3> gradient;  // per corner: the gradient of its barycentric coordinate
  double area;                                    // of the rest triangle; positive when counter-clockwise
};

// rest: the face's corners in its own plane, counter-clockwise.
inline FaceFrame frame_of(const std::array<Vec2, 3>& rest) {
  const double e1x = rest[1][0] - rest[0][0], e1y = rest[1][1] - rest[0][1];
  const double e2x = rest[2][0] - rest[0][0], e2y = rest[2][1] - rest[0][1];
  const double det = e1x * e2y - e2x * e1y;
  // The inverse of the rest edge matrix [e1 e2]; its rows are the gradients of corners 1 and 2.
  const std::array<double, 4> inverse = {e2y / det, -e2x / det, -e1y / det, e1x / det};
  FaceFrame frame;
  frame.gradient[1] = {inverse[0], inverse[1]};
  frame.gradient[2] = {inverse[2], inverse[3]};
  frame.gradient[0] = {-inverse[0] - inverse[2], -inverse[1] - inverse[3]};
  frame.area = 0.5 * det;
  return frame;
}

}  // namespace flatcut
