// Midpoint subdivision of a triangle soup, for benchmark meshes of a chosen size made from real ones.
#pragma once

#include <algorithm>
#include <array>
#include <map>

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

}  // namespace flatcut
