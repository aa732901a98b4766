#include "core/flatten/unfolding.h"

#include <algorithm>
#include <cmath>

namespace flatcut::flattening {

Unfolding unfold(PieceLayout& layout, int iterations, bool keep_factor) {
  Unfolding result;
  const auto& faces = layout.faces();
  std::vector<Vec2>& uv = layout.uv;
  // Vertex 0 is held (the energy does not see translations); vertex v > 0 is unknown v - 1.
  const auto n = static_cast<std::uint32_t>(layout.vertex_count() - 1);
  if (iterations <= 0 || n == 0) return result;
  const auto unknown = [](std::uint32_t v) { return v > 0 ? v - 1 : held; };
  // Each face's edges in its own plane, and their cotangent weights.
  struct FlatFace {
    std::array<Vec2, 3> edge;      // corner k - corner k+1 of the flat copy
    std::array<double, 3> weight;  // of edge k, from the angle at corner k+2
  };
  HugePageVector<FlatFace> flat(faces.size());
  const std::vector<std::array<Vec2, 3>> rest = layout.rest_triangles();
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (std::size_t k = 0; k < 3; ++k) {
      const Vec2& a = rest[f][k];
      const Vec2& b = rest[f][(k + 1) % 3];
      const Vec2& o = rest[f][(k + 2) % 3];
      flat[f].edge[k] = {a[0] - b[0], a[1] - b[1]};
      const double ux = a[0] - o[0], uy = a[1] - o[1], vx = b[0] - o[0], vy = b[1] - o[1];
      const double cross = std::abs(ux * vy - uy * vx);
      // Clamped at a small positive weight: obtuse angles would make the system indefinite.
      flat[f].weight[k] = std::max(0.5 * (ux * vx + uy * vy) / std::max(cross, 1e-300), 1e-3);
    }
  }
  Entries entries;
  entries.reserve(12 * faces.size());  // grown instead, its copies were a sixth of a large job's page faults
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (std::size_t k = 0; k < 3; ++k) add_edge(entries, unknown(faces[f][k]), unknown(faces[f][(k + 1) % 3]), flat[f].weight[k]);
  }
  PlanarSolver solver(n, entries, keep_factor ? PlanarSolver::Storage::rounded : PlanarSolver::Storage::exact);
  if (!solver.ok()) {
    result.solver_failed = true;
    return result;
  }
  // The global step's residual b - A x: what each edge's rotated flat copy pulls beyond where the edge
  // is (the held vertex's side of A x cancels against its side of b).
  std::vector<Vec2> residual(n);
  for (int iteration = 0; iteration < iterations; ++iteration) {
    std::fill(residual.begin(), residual.end(), Vec2{0.0, 0.0});
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const auto& c = faces[f];
      // Best rotation, from the weighted covariance of the face's edges (flat copy against current): its
      // cosine and sine are (a + d, cc - b) normalised.
      double a = 0, b = 0, cc = 0, d = 0;
      std::array<Vec2, 3> now;  // edge k as it lies
      for (std::size_t k = 0; k < 3; ++k) {
        const double w = flat[f].weight[k], ex = flat[f].edge[k][0], ey = flat[f].edge[k][1];
        const Vec2 &from = uv[c[k]], &to = uv[c[(k + 1) % 3]];
        now[k] = {from[0] - to[0], from[1] - to[1]};
        a += w * now[k][0] * ex, b += w * now[k][0] * ey, cc += w * now[k][1] * ex, d += w * now[k][1] * ey;
      }
      const double length = std::sqrt((a + d) * (a + d) + (cc - b) * (cc - b));
      const double cs = length > 0 ? (a + d) / length : 1.0, sn = length > 0 ? (cc - b) / length : 0.0;
      for (std::size_t k = 0; k < 3; ++k) {
        const double w = flat[f].weight[k], ex = flat[f].edge[k][0], ey = flat[f].edge[k][1];
        const double rx = w * (cs * ex - sn * ey - now[k][0]), ry = w * (sn * ex + cs * ey - now[k][1]);
        const std::uint32_t from = c[k], to = c[(k + 1) % 3];
        if (from > 0) residual[from - 1][0] += rx, residual[from - 1][1] += ry;
        if (to > 0) residual[to - 1][0] -= rx, residual[to - 1][1] -= ry;
      }
    }
    solver.solve_in_place(residual);
    for (std::uint32_t i = 0; i < n; ++i) uv[i + 1][0] += residual[i][0], uv[i + 1][1] += residual[i][1];
  }
  if (keep_factor) result.factor.emplace(std::move(solver));
  return result;
}

}  // namespace flatcut::flattening
