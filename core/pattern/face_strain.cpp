#include "core/pattern/face_strain.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace flatcut {

std::vector<double> face_strain(const OpenedMesh& opened, std::span<const Vec3> positions, std::span<const Vec2> uv) {
  std::vector<double> strain(opened.faces.size(), 0.0);
  for (std::size_t f = 0; f < opened.faces.size(); ++f) {
    const auto& c = opened.faces[f];
    // The 3D triangle laid flat: corner 0 at the origin, corner 1 on the x axis.
    const Vec3 e1 = minus(positions[c[1]], positions[c[0]]), e2 = minus(positions[c[2]], positions[c[0]]);
    const double l1 = norm(e1);
    const double doubled = norm(cross(e1, e2));
    if (!(l1 > 0) || !(doubled > 0)) continue;
    const double px = dot(e1, e2) / l1, py = doubled / l1;  // corner 2; corner 1 is (l1, 0)
    const Vec2 q1{uv[c[1]][0] - uv[c[0]][0], uv[c[1]][1] - uv[c[0]][1]};
    const Vec2 q2{uv[c[2]][0] - uv[c[0]][0], uv[c[2]][1] - uv[c[0]][1]};
    // J = [q1 q2] [p1 p2]^-1 with p1 = (l1, 0), p2 = (px, py).
    const double a = q1[0] / l1, c0 = q1[1] / l1;
    const double b = (q2[0] - a * px) / py, d = (q2[1] - c0 * px) / py;
    // The singular values of [a b; c d] as Q + R and Q - R, without the cancellation of the
    // characteristic polynomial's roots; Q - R takes the determinant's sign (Q^2 - R^2 = ad - bc).
    const double q = 0.5 * std::sqrt((a + d) * (a + d) + (c0 - b) * (c0 - b));
    const double r = 0.5 * std::sqrt((a - d) * (a - d) + (c0 + b) * (c0 + b));
    strain[f] = std::max(q + r - 1.0, 1.0 - (q - r));
  }
  return strain;
}

std::vector<PieceStrain> piece_strain(const OpenedMesh& opened, std::span<const Vec3> positions,
                                      std::span<const double> strain, double quantile, double bound) {
  std::vector<PieceStrain> result(opened.pieces.size());
  std::vector<std::vector<std::uint32_t>> faces(opened.pieces.size());
  std::vector<double> area(opened.faces.size());
  for (std::uint32_t f = 0; f < opened.faces.size(); ++f) {
    const auto& c = opened.faces[f];
    area[f] = 0.5 * doubled_area(positions[c[0]], positions[c[1]], positions[c[2]]);
    faces[opened.piece[f]].push_back(f);
  }
  for (std::size_t p = 0; p < faces.size(); ++p) {
    PieceStrain& piece = result[p];
    std::vector<std::uint32_t>& order = faces[p];
    std::sort(order.begin(), order.end(), [&](std::uint32_t x, std::uint32_t y) { return strain[x] < strain[y]; });
    for (std::uint32_t f : order) {
      piece.area += area[f];
      if (strain[f] > bound) piece.share_over_bound += area[f];
    }
    if (order.empty() || !(piece.area > 0)) continue;
    piece.largest = strain[order.back()];
    piece.share_over_bound /= piece.area;
    double covered = 0.0;
    piece.at_quantile = piece.largest;
    for (std::uint32_t f : order) {
      covered += area[f];
      if (covered >= quantile * piece.area) {
        piece.at_quantile = strain[f];
        break;
      }
    }
  }
  return result;
}

}  // namespace flatcut
