// Midpoint subdivision of a triangle soup, for benchmark meshes of a chosen size made from real ones.
#pragma once

#include <algorithm>
#include <array>
#include <map>
#include <tuple>
#include <utility>
#include <vector>

#include "core/mesh/polygon_soup.h"

namespace flatcut {

// Splits every triangle into 4 at its edge midpoints, `levels` times (4^levels times the faces).
inline PolygonSoup subdivided(PolygonSoup soup, int levels) {
  for (int level = 0; level < levels; ++level) {
    PolygonSoup finer;
    finer.positions = soup.positions;
    std::map<std::pair<std::int64_t, std::int64_t>, std::int64_t> midpoint;
    auto middle = [&](std::int64_t a, std::int64_t b) {
      auto [it, inserted] = midpoint.try_emplace({std::min(a, b), std::max(a, b)}, 0);
      if (inserted) {
        const Vec3& p = soup.positions[static_cast<std::size_t>(a)];
        const Vec3& q = soup.positions[static_cast<std::size_t>(b)];
        it->second = static_cast<std::int64_t>(finer.positions.size());
        finer.positions.push_back({(p[0] + q[0]) / 2, (p[1] + q[1]) / 2, (p[2] + q[2]) / 2});
      }
      return it->second;
    };
    for (std::size_t f = 0; f < soup.polygon_count(); ++f) {
      const auto c = soup.polygon(f);
      const std::int64_t ab = middle(c[0], c[1]), bc = middle(c[1], c[2]), ca = middle(c[2], c[0]);
      for (const auto& t : {std::array{c[0], ab, ca}, std::array{ab, c[1], bc}, std::array{ca, bc, c[2]}, std::array{ab, bc, ca}}) {
        for (auto v : t) finer.add_polygon_corner(v);
        finer.close_polygon();
      }
    }
    soup = std::move(finer);
  }
  return soup;
}

// Splits every triangle into k^2 on the points that cut its edges into k equal parts (k = 2^levels
// gives subdivided()'s points, numbered otherwise), for sizes between subdivided()'s powers of 4. The
// new points lie in the old triangles' planes: the curvature stays at the old vertices.
inline PolygonSoup split_triangles(const PolygonSoup& soup, int k) {
  PolygonSoup finer;
  finer.positions = soup.positions;
  // A point on edge {a, b} by its step from the lower-numbered end.
  std::map<std::tuple<std::int64_t, std::int64_t, int>, std::int64_t> on_edge;
  const auto add_point = [&](const Vec3& a, const Vec3& b, const Vec3& c, int i, int j) {
    const double s = static_cast<double>(i) / k, t = static_cast<double>(j) / k;
    finer.positions.push_back({a[0] + s * (b[0] - a[0]) + t * (c[0] - a[0]), a[1] + s * (b[1] - a[1]) + t * (c[1] - a[1]),
                               a[2] + s * (b[2] - a[2]) + t * (c[2] - a[2])});
    return static_cast<std::int64_t>(finer.positions.size() - 1);
  };
  for (std::size_t f = 0; f < soup.polygon_count(); ++f) {
    const auto corner = soup.polygon(f);
    const Vec3 &a = soup.positions[static_cast<std::size_t>(corner[0])], &b = soup.positions[static_cast<std::size_t>(corner[1])],
               &c = soup.positions[static_cast<std::size_t>(corner[2])];
    // Point (i, j) is a + i/k (b - a) + j/k (c - a), for i + j <= k.
    const auto point = [&](int i, int j) -> std::int64_t {
      if (i == 0 && j == 0) return corner[0];
      if (i == k) return corner[1];
      if (j == k) return corner[2];
      std::int64_t from = -1, to = -1;
      int step = 0;
      if (j == 0) from = corner[0], to = corner[1], step = i;            // on edge a b
      else if (i == 0) from = corner[0], to = corner[2], step = j;       // on edge a c
      else if (i + j == k) from = corner[1], to = corner[2], step = j;   // on edge b c
      else return add_point(a, b, c, i, j);                              // inside: this face's own
      if (from > to) std::swap(from, to), step = k - step;
      auto [it, inserted] = on_edge.try_emplace({from, to, step}, 0);
      if (inserted) it->second = add_point(a, b, c, i, j);
      return it->second;
    };
    std::vector<std::vector<std::int64_t>> grid(static_cast<std::size_t>(k) + 1);
    for (int i = 0; i <= k; ++i) {
      for (int j = 0; i + j <= k; ++j) grid[static_cast<std::size_t>(i)].push_back(point(i, j));
    }
    const auto at = [&](int i, int j) { return grid[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]; };
    for (int i = 0; i < k; ++i) {
      for (int j = 0; i + j < k; ++j) {
        for (auto v : {at(i, j), at(i + 1, j), at(i, j + 1)}) finer.add_polygon_corner(v);
        finer.close_polygon();
        if (i + j + 1 < k) {
          for (auto v : {at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)}) finer.add_polygon_corner(v);
          finer.close_polygon();
        }
      }
    }
  }
  return finer;
}

}  // namespace flatcut
