// A planar triangulation whose rest shapes are its own, for the tests of the planar relaxations.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "core/mesh/vector_math.h"

namespace flatcut::testing {

// An n x n grid of unit squares split into counter-clockwise triangles; rest shapes are the grid's own.
struct PlanarGrid {
  int n;
  std::vector<Vec2> points;
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<std::array<Vec2, 3>> rest;

  explicit PlanarGrid(int size) : n(size) {
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) points.push_back({static_cast<double>(i), static_cast<double>(j)});
    }
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
    for (const auto& f : faces) rest.push_back({points[f[0]], points[f[1]], points[f[2]]});
  }

  std::uint32_t id(int i, int j) const { return static_cast<std::uint32_t>(i * (n + 1) + j); }

  bool on_rim(std::uint32_t v) const {
    const int i = static_cast<int>(v) / (n + 1), j = static_cast<int>(v) % (n + 1);
    return i == 0 || j == 0 || i == n || j == n;
  }

  double min_signed_area(const std::vector<Vec2>& uv) const {
    double least = 1e300;
    for (const auto& f : faces) least = std::min(least, 0.5 * doubled_signed_area(uv[f[0]], uv[f[1]], uv[f[2]]));
    return least;
  }
};

}  // namespace flatcut::testing
