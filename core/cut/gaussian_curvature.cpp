#include "core/cut/gaussian_curvature.h"

#include <cmath>
#include <numbers>

#include "core/mesh/vector_math.h"

namespace flatcut {
std::vector<double> gaussian_curvature(const MeshGraph& graph, const CurvatureOptions& options) {
  const std::size_t n = graph.vertex_count();
  std::vector<double> angle_sum(n, 0.0), area_sum(n, 0.0);
  for (const auto& face : graph.faces) {
    const Vec3 e0 = minus(graph.positions[face[1]], graph.positions[face[0]]);
    const Vec3 e1 = minus(graph.positions[face[2]], graph.positions[face[1]]);
    const Vec3 e2 = minus(graph.positions[face[0]], graph.positions[face[2]]);
    const double twice_area = doubled_area(graph.positions[face[0]], graph.positions[face[1]], graph.positions[face[2]]);
    // atan2(|a x b|, a . b) is accurate for the needle-thin corners that acos loses.
    const double angles[3] = {std::atan2(twice_area, -dot(e2, e0)), std::atan2(twice_area, -dot(e0, e1)),
                              std::atan2(twice_area, -dot(e1, e2))};
    for (int k = 0; k < 3; ++k) {
      angle_sum[face[static_cast<std::size_t>(k)]] += angles[k];
      area_sum[face[static_cast<std::size_t>(k)]] += 0.5 * twice_area;
    }
  }
  std::vector<double> kappa(n, 0.0);
  for (std::size_t v = 0; v < n; ++v) {
    if (graph.boundary_vertex[v] || area_sum[v] <= 0.0) continue;
    const double deficit = 2.0 * std::numbers::pi - angle_sum[v];
    if (std::abs(deficit) < options.flat_deficit_tolerance) continue;
    kappa[v] = deficit / (area_sum[v] / 3.0);
  }
  return kappa;
}

}  // namespace flatcut
