#include "core/flatten/unfolding.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <span>

#include "core/numerics/anderson_acceleration.h"

namespace flatcut::flattening {

namespace {

// A face's edges in its own plane (edge k: corner k - corner k+1 of the flat copy) and their
// cotangent weights (edge k's from the angle at corner k+2).
struct FlatFace {
  std::array<Vec2, 3> edge;
  std::array<double, 3> weight;
};

HugePageVector<FlatFace> flat_faces(const PieceLayout& layout) {
  const std::vector<std::array<Vec2, 3>> rest = layout.rest_triangles();
  HugePageVector<FlatFace> flat(rest.size());
  for (std::size_t f = 0; f < rest.size(); ++f) {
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
  return flat;
}

// The cotangent Laplacian over every vertex but the held vertex 0 (unknown v - 1 for vertex v), with
// `extra` on top.
Entries laplacian_entries(const PieceLayout& layout, const HugePageVector<FlatFace>& flat, std::span<const EdgeWeight> extra) {
  const auto& faces = layout.faces();
  const auto unknown = [](std::uint32_t v) { return v > 0 ? v - 1 : held; };
  Entries entries;
  entries.reserve(12 * faces.size() + 4 * extra.size());  // grown instead, its copies were a sixth of a large job's page faults
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (std::size_t k = 0; k < 3; ++k) add_edge(entries, unknown(faces[f][k]), unknown(faces[f][(k + 1) % 3]), flat[f].weight[k]);
  }
  for (const EdgeWeight& e : extra) add_edge(entries, unknown(e.a), unknown(e.b), e.weight);
  return entries;
}

}  // namespace

PlanarSolver factorise_cotangent_laplacian(const PieceLayout& layout, std::span<const EdgeWeight> extra) {
  return PlanarSolver(layout.vertex_count() - 1, laplacian_entries(layout, flat_faces(layout), extra), PlanarSolver::Storage::rounded);
}

Unfolding unfold(PieceLayout& layout, int iterations, bool keep_factor, bool accelerated, double relative_tolerance) {
  Unfolding result;
  const auto& faces = layout.faces();
  std::vector<Vec2>& uv = layout.uv;
  // Vertex 0 is held (the energy does not see translations); vertex v > 0 is unknown v - 1.
  const auto n = static_cast<std::uint32_t>(layout.vertex_count() - 1);
  if (iterations <= 0 || n == 0) return result;
  const HugePageVector<FlatFace> flat = flat_faces(layout);
  const Entries entries = laplacian_entries(layout, flat, {});
  PlanarSolver solver(n, entries, keep_factor ? PlanarSolver::Storage::rounded : PlanarSolver::Storage::exact);
  if (!solver.ok()) {
    result.solver_failed = true;
    return result;
  }
  // The local step at `at`: each face's best rotation of its flat copy, from the weighted covariance of
  // its edges (flat copy against current: cosine and sine are (a + d, cc - b) normalised); writes the
  // global step's residual b - A x (what each edge's rotated copy pulls beyond where the edge is; the
  // held vertex's side of A x cancels against its side of b) and returns the energy
  // sum w |R e_flat - e|^2 with those rotations.
  const auto local_step = [&](const std::vector<Vec2>& at, std::vector<Vec2>& residual) {
    std::fill(residual.begin(), residual.end(), Vec2{0.0, 0.0});
    double energy = 0.0;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const auto& c = faces[f];
      double a = 0, b = 0, cc = 0, d = 0;
      std::array<Vec2, 3> now;  // edge k as it lies
      for (std::size_t k = 0; k < 3; ++k) {
        const double w = flat[f].weight[k], ex = flat[f].edge[k][0], ey = flat[f].edge[k][1];
        const Vec2 &from = at[c[k]], &to = at[c[(k + 1) % 3]];
        now[k] = {from[0] - to[0], from[1] - to[1]};
        a += w * now[k][0] * ex, b += w * now[k][0] * ey, cc += w * now[k][1] * ex, d += w * now[k][1] * ey;
      }
      const double length = std::sqrt((a + d) * (a + d) + (cc - b) * (cc - b));
      const double cs = length > 0 ? (a + d) / length : 1.0, sn = length > 0 ? (cc - b) / length : 0.0;
      for (std::size_t k = 0; k < 3; ++k) {
        const double w = flat[f].weight[k], ex = flat[f].edge[k][0], ey = flat[f].edge[k][1];
        const double dx = cs * ex - sn * ey - now[k][0], dy = sn * ex + cs * ey - now[k][1];
        energy += w * (dx * dx + dy * dy);
        const double rx = w * dx, ry = w * dy;
        const std::uint32_t from = c[k], to = c[(k + 1) % 3];
        if (from > 0) residual[from - 1][0] += rx, residual[from - 1][1] += ry;
        if (to > 0) residual[to - 1][0] -= rx, residual[to - 1][1] -= ry;
      }
    }
    return energy;
  };
  // Anderson acceleration (anderson_acceleration.h) over the last 5 steps when asked, its iterate kept
  // only when its energy is below the plain step's, so that the energy still falls monotonically.
  std::optional<AndersonAcceleration> anderson;
  if (accelerated) anderson.emplace(2 * static_cast<std::size_t>(n), 5);
  const auto unknowns_of = [n](std::vector<Vec2>& points) { return std::span<double>(points[1].data(), 2 * static_cast<std::size_t>(n)); };
  std::vector<Vec2> residual(n), next_residual(n), candidate_residual(n);
  std::vector<Vec2> next, candidate(uv.size());
  double current = local_step(uv, residual);
  for (int iteration = 0; iteration < iterations; ++iteration) {
    solver.solve_in_place(residual);
    next = uv;
    for (std::uint32_t i = 0; i < n; ++i) next[i + 1][0] += residual[i][0], next[i + 1][1] += residual[i][1];
    if (!accelerated && iteration + 1 == iterations) {
      uv.swap(next);
      break;
    }
    double energy = local_step(next, next_residual);
    if (anderson) {
      candidate[0] = uv[0];
      if (anderson->accelerate(unknowns_of(uv), unknowns_of(next), unknowns_of(candidate))) {
        const double candidate_energy = local_step(candidate, candidate_residual);
        if (candidate_energy < energy) next.swap(candidate), next_residual.swap(candidate_residual), energy = candidate_energy;
      }
    }
    uv.swap(next);
    residual.swap(next_residual);
    result.steps = iteration + 1;
    // The energy is never below 0 and falls by every step; stop once a step takes off less than the
    // tolerance's share of it.
    const bool settled = current - energy <= relative_tolerance * current;
    current = energy;
    if (settled) break;
  }
  if (!accelerated) result.steps = iterations;
  if (keep_factor) result.factor.emplace(std::move(solver));
  return result;
}

}  // namespace flatcut::flattening
