#include "core/pattern/pattern_overlaps.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/pattern/grid_pairs.h"

namespace flatcut {
namespace {

using Triangle = std::array<Vec2, 3>;

// Whether an edge of t (counter-clockwise) has all of u on its outer side, up to a billionth of its
// length: faces that only touch (the two sides of a seam that has not opened) do not overlap.
bool separated_by_an_edge_of(const Triangle& t, const Triangle& u) {
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec2& p = t[k];
    const Vec2& q = t[(k + 1) % 3];
    const double ex = q[0] - p[0], ey = q[1] - p[1];
    const double tolerance = 1e-9 * (ex * ex + ey * ey);
    bool all_outside = true;
    for (const Vec2& r : u) {
      if (ex * (r[1] - p[1]) - ey * (r[0] - p[0]) > tolerance) {
        all_outside = false;
        break;
      }
    }
    if (all_outside) return true;
  }
  return false;
}

// Two triangles overlap unless an edge of one separates them (the separating axis theorem).
bool triangles_overlap(const Triangle& t, const Triangle& u) {
  return !separated_by_an_edge_of(t, u) && !separated_by_an_edge_of(u, t);
}

// Face f's corners in the pattern, counter-clockwise whatever its orientation: a flipped face covers
// the same ground, and the edge tests and the clipping take their triangles counter-clockwise (taken
// as they were, flipped faces hid overlaps).
Triangle counter_clockwise(const OpenedMesh& opened, std::span<const Vec2> uv, std::uint32_t f) {
  const auto& c = opened.faces[f];
  Triangle t{uv[c[0]], uv[c[1]], uv[c[2]]};
  if (doubled_signed_area(t[0], t[1], t[2]) < 0) std::swap(t[1], t[2]);
  return t;
}

}  // namespace

// Candidates from a grid of cells the size of the mean 2D edge.
std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapping_face_pairs(const OpenedMesh& opened, std::span<const Vec2> uv) {
  const std::size_t face_count = opened.faces.size();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  if (face_count < 2) return pairs;
  double length_sum = 0.0;
  std::vector<PlaneBox> boxes(face_count);
  for (std::size_t f = 0; f < face_count; ++f) {
    const auto& c = opened.faces[f];
    length_sum += distance(uv[c[0]], uv[c[1]]) + distance(uv[c[1]], uv[c[2]]) + distance(uv[c[2]], uv[c[0]]);
    const auto [x_low, x_high] = std::minmax({uv[c[0]][0], uv[c[1]][0], uv[c[2]][0]});
    const auto [y_low, y_high] = std::minmax({uv[c[0]][1], uv[c[1]][1], uv[c[2]][1]});
    boxes[f] = {x_low, y_low, x_high, y_high};
  }
  if (!(length_sum > 0)) return pairs;
  const auto triangle = [&](std::uint32_t f) { return counter_clockwise(opened, uv, f); };
  for_each_pair_sharing_a_cell(boxes, length_sum / static_cast<double>(3 * face_count), [&](std::uint32_t f, std::uint32_t g) {
    if (opened.piece[f] != opened.piece[g]) return;
    const auto& a = opened.faces[f];
    const auto& b = opened.faces[g];
    if (std::any_of(a.begin(), a.end(), [&](std::uint32_t v) { return v == b[0] || v == b[1] || v == b[2]; })) return;
    if (triangles_overlap(triangle(f), triangle(g))) pairs.emplace_back(f, g);
  });
  std::sort(pairs.begin(), pairs.end());
  return pairs;
}

std::vector<bool> overlapping_faces(const OpenedMesh& opened, std::span<const Vec2> uv) {
  std::vector<bool> overlapping(opened.faces.size(), false);
  for (const auto& [f, g] : overlapping_face_pairs(opened, uv)) overlapping[f] = overlapping[g] = true;
  return overlapping;
}

namespace {

// The part of convex polygon `polygon` on the left of the line p -> q (Sutherland-Hodgman, one edge).
std::vector<Vec2> clipped_left_of(const std::vector<Vec2>& polygon, const Vec2& p, const Vec2& q) {
  const auto side = [&](const Vec2& r) { return doubled_signed_area(p, q, r); };
  std::vector<Vec2> kept;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % polygon.size()];
    const double sa = side(a), sb = side(b);
    if (sa >= 0) kept.push_back(a);
    if ((sa >= 0) != (sb >= 0)) {
      const double t = sa / (sa - sb);
      kept.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])});
    }
  }
  return kept;
}

double polygon_area(const std::vector<Vec2>& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % polygon.size()];
    twice += a[0] * b[1] - a[1] * b[0];
  }
  return 0.5 * std::abs(twice);
}

}  // namespace

double shared_area(const OpenedMesh& opened, std::span<const Vec2> uv,
                   std::span<const std::pair<std::uint32_t, std::uint32_t>> pairs) {
  double total = 0.0;
  for (const auto& [f, g] : pairs) {
    const Triangle a = counter_clockwise(opened, uv, f), b = counter_clockwise(opened, uv, g);
    std::vector<Vec2> polygon(a.begin(), a.end());
    for (std::size_t k = 0; k < 3 && !polygon.empty(); ++k) polygon = clipped_left_of(polygon, b[k], b[(k + 1) % 3]);
    total += polygon.size() >= 3 ? polygon_area(polygon) : 0.0;
  }
  return total;
}

double overlap_share(const OpenedMesh& opened, std::span<const Vec2> uv) {
  double area = 0.0;
  for (const auto& c : opened.faces) area += 0.5 * std::abs(doubled_signed_area(uv[c[0]], uv[c[1]], uv[c[2]]));
  return area > 0 ? shared_area(opened, uv, overlapping_face_pairs(opened, uv)) / area : 0.0;
}

}  // namespace flatcut
