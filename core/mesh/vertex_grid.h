// A mesh's vertices hashed into cubes of one side, for the nearest vertex to a point within that side:
// it lies in the point's cube or one of the 26 around it.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "core/mesh/mesh_graph.h"
#include "core/mesh/vector_math.h"

namespace flatcut {

class VertexGrid {
 public:
  // cell: the cubes' side (not above 0: 1).
  VertexGrid(const MeshGraph& graph, double cell) : graph_(graph), cell_(cell > 0.0 ? cell : 1.0) {
    for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) cells_[key(cube_of(graph.positions[v]))].push_back(v);
  }

  // The vertex nearest to `point` no farther than `radius` (at most the cell side), the lowest id of
  // those equally near; none if there is none.
  std::optional<std::uint32_t> nearest(const Vec3& point, double radius) const {
    const auto [x, y, z] = cube_of(point);
    std::optional<std::uint32_t> best;
    double best_distance = radius * radius;
    for (std::int64_t dx = -1; dx <= 1; ++dx) {
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        for (std::int64_t dz = -1; dz <= 1; ++dz) {
          const auto found = cells_.find(key({x + dx, y + dy, z + dz}));
          if (found == cells_.end()) continue;
          for (std::uint32_t v : found->second) {
            const double d = squared_distance(graph_.positions[v], point);
            if (d <= best_distance && (!best || d < best_distance || v < *best)) {
              best = v;
              best_distance = d;
            }
          }
        }
      }
    }
    return best;
  }

  double cell() const { return cell_; }

 private:
  std::array<std::int64_t, 3> cube_of(const Vec3& p) const {
    return {static_cast<std::int64_t>(std::floor(p[0] / cell_)), static_cast<std::int64_t>(std::floor(p[1] / cell_)),
            static_cast<std::int64_t>(std::floor(p[2] / cell_))};
  }
  static std::uint64_t key(const std::array<std::int64_t, 3>& c) {
    // 21 bits a coordinate: cubes far apart may share a key, which only costs a longer list.
    const auto bits = [](std::int64_t x) { return static_cast<std::uint64_t>(x) & 0x1fffff; };
    return bits(c[0]) << 42 | bits(c[1]) << 21 | bits(c[2]);
  }

  const MeshGraph& graph_;
  double cell_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

}  // namespace flatcut
