#include "core/pattern/face_strain.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <optional>

namespace flatcut {

namespace {

// Face f's map from its 3D triangle laid flat (corner 0 at the origin, corner 1 on the x axis, corner 2
// above it) to its 2D triangle: J = [a b; c d], with the flat frame's axes in 3D. None for a face of
// no 3D area.
struct FlatMap {
  double a, b, c, d;
  Vec3 x_axis, y_axis;
};

std::optional<FlatMap> flat_map(const std::array<std::uint32_t, 3>& corners, std::span<const Vec3> positions, std::span<const Vec2> uv) {
  const Vec3 e1 = minus(positions[corners[1]], positions[corners[0]]), e2 = minus(positions[corners[2]], positions[corners[0]]);
  const double l1 = norm(e1);
  const Vec3 n = cross(e1, e2);
  const double doubled = norm(n);
  if (!(l1 > 0) || !(doubled > 0)) return std::nullopt;
  const double px = dot(e1, e2) / l1, py = doubled / l1;  // corner 2; corner 1 is (l1, 0)
  const Vec2 q1{uv[corners[1]][0] - uv[corners[0]][0], uv[corners[1]][1] - uv[corners[0]][1]};
  const Vec2 q2{uv[corners[2]][0] - uv[corners[0]][0], uv[corners[2]][1] - uv[corners[0]][1]};
  // J = [q1 q2] [p1 p2]^-1 with p1 = (l1, 0), p2 = (px, py).
  const double a = q1[0] / l1, c = q1[1] / l1;
  const Vec3 x_axis{e1[0] / l1, e1[1] / l1, e1[2] / l1};
  return FlatMap{a, (q2[0] - a * px) / py, c, (q2[1] - c * px) / py, x_axis,
                 cross(Vec3{n[0] / doubled, n[1] / doubled, n[2] / doubled}, x_axis)};
}

}  // namespace

std::vector<double> face_strain(const OpenedMesh& opened, std::span<const Vec3> positions, std::span<const Vec2> uv) {
  std::vector<double> strain(opened.faces.size(), 0.0);
  for (std::size_t f = 0; f < opened.faces.size(); ++f) {
    const std::optional<FlatMap> map = flat_map(opened.faces[f], positions, uv);
    if (!map) continue;
    const double a = map->a, b = map->b, c0 = map->c, d = map->d;
    // The singular values of [a b; c d] as Q + R and Q - R, without the cancellation of the
    // characteristic polynomial's roots; Q - R takes the determinant's sign (Q^2 - R^2 = ad - bc).
    const double q = 0.5 * std::sqrt((a + d) * (a + d) + (c0 - b) * (c0 - b));
    const double r = 0.5 * std::sqrt((a - d) * (a - d) + (c0 + b) * (c0 + b));
    strain[f] = std::max(q + r - 1.0, 1.0 - (q - r));
  }
  return strain;
}

namespace {

// Per piece, the unit direction of its principal axis in `uv` (the layout's default grain).
std::vector<Vec2> principal_axes(const OpenedMesh& opened, std::span<const Vec2> uv) {
  const std::size_t pieces = opened.pieces.size();
  std::vector<std::array<double, 3>> sums(pieces, {0, 0, 0});  // vertices, sum of x, sum of y
  std::vector<std::array<double, 3>> moments(pieces, {0, 0, 0});
  std::vector<bool> seen(uv.size(), false);
  std::vector<std::uint32_t> piece_of(uv.size(), 0);
  for (std::size_t f = 0; f < opened.faces.size(); ++f) {
    for (std::uint32_t v : opened.faces[f]) {
      if (seen[v]) continue;
      seen[v] = true;
      piece_of[v] = opened.piece[f];
      auto& sum = sums[opened.piece[f]];
      sum[0] += 1, sum[1] += uv[v][0], sum[2] += uv[v][1];
    }
  }
  for (std::size_t v = 0; v < uv.size(); ++v) {
    if (!seen[v]) continue;
    const auto& sum = sums[piece_of[v]];
    const double x = uv[v][0] - sum[1] / sum[0], y = uv[v][1] - sum[2] / sum[0];
    auto& m = moments[piece_of[v]];
    m[0] += x * x, m[1] += x * y, m[2] += y * y;
  }
  std::vector<Vec2> axes(pieces);
  for (std::size_t p = 0; p < pieces; ++p) {
    const double angle = 0.5 * std::atan2(2 * moments[p][1], moments[p][0] - moments[p][2]);
    axes[p] = {std::cos(angle), std::sin(angle)};
  }
  return axes;
}

}  // namespace

FabricStrain fabric_strain(const OpenedMesh& opened, std::span<const Vec3> positions, std::span<const Vec2> uv,
                           std::span<const std::optional<Vec3>> grains) {
  const std::vector<double> isotropic = face_strain(opened, positions, uv);
  const std::vector<Vec2> axes = principal_axes(opened, uv);
  FabricStrain fabric{isotropic, isotropic};
  for (std::size_t f = 0; f < opened.faces.size(); ++f) {
    const std::optional<FlatMap> map = flat_map(opened.faces[f], positions, uv);
    if (!map) continue;
    const auto [a, b, c0, d, x_axis, y_axis] = *map;
    const double det = a * d - b * c0;
    if (!(det > 0)) {
      fabric.warp[f] = fabric.weft[f] = 2.0;
      continue;
    }
    // The warp fibre in the flat frame: the grain's part in the face's plane, or the fibre J maps onto
    // the piece's principal axis (J^-1 of it).
    Vec2 fibre{0.0, 0.0};
    if (const auto& grain = grains[opened.piece[f]]) {
      const double length = norm(*grain);
      fibre = {dot(*grain, x_axis) / length, dot(*grain, y_axis) / length};
      if (std::hypot(fibre[0], fibre[1]) < 1e-6) continue;  // the grain stands normal to the face
    } else {
      const Vec2& g = axes[opened.piece[f]];
      fibre = {(d * g[0] - b * g[1]) / det, (-c0 * g[0] + a * g[1]) / det};
    }
    const double length = std::hypot(fibre[0], fibre[1]);
    const Vec2 warp{fibre[0] / length, fibre[1] / length}, weft{-warp[1], warp[0]};
    fabric.warp[f] = std::abs(std::hypot(a * warp[0] + b * warp[1], c0 * warp[0] + d * warp[1]) - 1.0);
    fabric.weft[f] = std::abs(std::hypot(a * weft[0] + b * weft[1], c0 * weft[0] + d * weft[1]) - 1.0);
  }
  return fabric;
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
