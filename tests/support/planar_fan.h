// A planar piece whose rest shapes cannot lie flat without overlapping: a fan of `rings` rings around a
// corner vertex, its rest triangles spanning `rest_angle` radians there (more than 2 pi: the isometric
// layout wraps round over itself, as a surface with too much angle at its rim does), laid out first
// over `start_angle` (under 2 pi: no overlap, no flip). For the tests of the relaxations that keep
// outlines apart.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/mesh/vector_math.h"

namespace flatcut::testing {

struct PlanarFan {
  int rings, sectors;
  std::vector<Vec2> start;
  std::vector<Vec2> developed;  // every rest triangle where it lies in the rest layout: over itself
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<std::array<Vec2, 3>> rest;
  std::vector<std::uint32_t> outline;  // the boundary loop

  PlanarFan(int ring_count, int sector_count, double rest_angle, double start_angle) : rings(ring_count), sectors(sector_count) {
    const auto place = [&](double angle) {
      std::vector<Vec2> points = {{0.0, 0.0}};
      for (int k = 1; k <= rings; ++k) {
        for (int j = 0; j <= sectors; ++j) {
          const double a = angle * j / sectors;
          points.push_back({k * std::cos(a), k * std::sin(a)});
        }
      }
      return points;
    };
    start = place(start_angle);
    developed = place(rest_angle);
    for (int j = 0; j < sectors; ++j) faces.push_back({0, id(1, j), id(1, j + 1)});
    for (int k = 1; k < rings; ++k) {
      for (int j = 0; j < sectors; ++j) {
        faces.push_back({id(k, j), id(k + 1, j), id(k + 1, j + 1)});
        faces.push_back({id(k, j), id(k + 1, j + 1), id(k, j + 1)});
      }
    }
    for (const auto& f : faces) rest.push_back({developed[f[0]], developed[f[1]], developed[f[2]]});
    outline.push_back(0);
    for (int k = 1; k <= rings; ++k) outline.push_back(id(k, 0));
    for (int j = 1; j <= sectors; ++j) outline.push_back(id(rings, j));
    for (int k = rings - 1; k >= 1; --k) outline.push_back(id(k, sectors));
  }

  std::uint32_t id(int ring, int j) const { return static_cast<std::uint32_t>(1 + (ring - 1) * (sectors + 1) + j); }
};

// Pairs of the loop's edges that cross (sharing no end).
inline int crossings_of(const std::vector<Vec2>& uv, const std::vector<std::uint32_t>& loop) {
  int count = 0;
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;
      const Vec2 &a = uv[loop[i]], &b = uv[loop[(i + 1) % n]], &c = uv[loop[j]], &d = uv[loop[(j + 1) % n]];
      const double d1 = doubled_signed_area(a, b, c), d2 = doubled_signed_area(a, b, d);
      const double d3 = doubled_signed_area(c, d, a), d4 = doubled_signed_area(c, d, b);
      if (d1 * d2 < 0 && d3 * d4 < 0) ++count;
    }
  }
  return count;
}

}  // namespace flatcut::testing
