#include "core/algorithms/pattern_overlaps.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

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

}  // namespace

// Through a uniform grid of cells the size of the mean 2D edge: a pair is tested in the first cell
// both faces' bounding boxes cover.
std::vector<std::pair<std::uint32_t, std::uint32_t>> overlapping_face_pairs(const OpenedMesh& opened, std::span<const Vec2> uv) {
  const std::size_t face_count = opened.faces.size();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  if (face_count < 2) return pairs;
  double length_sum = 0.0;
  for (const auto& c : opened.faces) length_sum += distance(uv[c[0]], uv[c[1]]) + distance(uv[c[1]], uv[c[2]]) + distance(uv[c[2]], uv[c[0]]);
  if (!(length_sum > 0)) return pairs;
  const double cell = length_sum / static_cast<double>(3 * face_count);
  const auto cell_of = [cell](double x) { return static_cast<std::int64_t>(std::floor(x / cell)); };
  const auto key = [](std::int64_t x, std::int64_t y) {
    return (static_cast<std::uint64_t>(x) << 32) ^ (static_cast<std::uint64_t>(y) & 0xffffffffu);
  };
  struct Box {
    std::int64_t x0, y0, x1, y1;
  };
  std::vector<Box> boxes(face_count);
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
  for (std::uint32_t f = 0; f < face_count; ++f) {
    const auto& c = opened.faces[f];
    const auto [x_low, x_high] = std::minmax({uv[c[0]][0], uv[c[1]][0], uv[c[2]][0]});
    const auto [y_low, y_high] = std::minmax({uv[c[0]][1], uv[c[1]][1], uv[c[2]][1]});
    boxes[f] = {cell_of(x_low), cell_of(y_low), cell_of(x_high), cell_of(y_high)};
    for (std::int64_t x = boxes[f].x0; x <= boxes[f].x1; ++x) {
      for (std::int64_t y = boxes[f].y0; y <= boxes[f].y1; ++y) cells[key(x, y)].push_back(f);
    }
  }
  const auto triangle = [&](std::uint32_t f) {
    const auto& c = opened.faces[f];
    return Triangle{uv[c[0]], uv[c[1]], uv[c[2]]};
  };
  for (const auto& [where, members] : cells) {
    for (std::size_t i = 0; i < members.size(); ++i) {
      const std::uint32_t f = members[i];
      for (std::size_t j = i + 1; j < members.size(); ++j) {
        const std::uint32_t g = members[j];
        if (opened.piece[f] != opened.piece[g]) continue;
        if (key(std::max(boxes[f].x0, boxes[g].x0), std::max(boxes[f].y0, boxes[g].y0)) != where) continue;
        const auto& a = opened.faces[f];
        const auto& b = opened.faces[g];
        if (std::any_of(a.begin(), a.end(), [&](std::uint32_t v) { return v == b[0] || v == b[1] || v == b[2]; })) continue;
        if (triangles_overlap(triangle(f), triangle(g))) pairs.emplace_back(std::min(f, g), std::max(f, g));
      }
    }
  }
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
  const auto side = [&](const Vec2& r) { return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]); };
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
    const auto& a = opened.faces[f];
    const auto& b = opened.faces[g];
    std::vector<Vec2> polygon = {uv[a[0]], uv[a[1]], uv[a[2]]};
    for (std::size_t k = 0; k < 3 && !polygon.empty(); ++k) polygon = clipped_left_of(polygon, uv[b[k]], uv[b[(k + 1) % 3]]);
    total += polygon.size() >= 3 ? polygon_area(polygon) : 0.0;
  }
  return total;
}

}  // namespace flatcut
