#include "core/flatten/conformal_map.h"

#include <array>
#include <cmath>

namespace flatcut::flattening {

bool conformal_map(PieceLayout& layout) {
  const TriMesh& mesh = layout.opened().topology;
  const std::size_t n = layout.vertex_count();
  // The held pair: a boundary vertex, and the boundary vertex farthest from it in 3D.
  std::vector<std::uint32_t> boundary;
  for (std::uint32_t f : layout.piece_faces()) {
    for (auto h : mesh.fh_range(mesh.face_handle(static_cast<int>(f)))) {
      if (h.opp().is_boundary()) boundary.push_back(layout.local(static_cast<std::uint32_t>(h.from().idx())));
    }
  }
  if (boundary.empty() || n < 3) return false;
  const std::uint32_t first = boundary.front();
  std::uint32_t second = first;
  double span = 0.0;
  for (std::uint32_t v : boundary) {
    const double d = distance(layout.local_position(first), layout.local_position(v));
    if (d > span) span = d, second = v;
  }
  if (second == first) return false;
  // Unknowns 2i and 2i+1 are u and v of the i-th vertex that is not held.
  std::vector<std::uint32_t> unknown(n);
  std::uint32_t count = 0;
  for (std::uint32_t v = 0; v < n; ++v) unknown[v] = v == first || v == second ? held : count++;
  std::vector<Vec2> uv(n, Vec2{0.0, 0.0});
  uv[second] = {span, 0.0};

  const auto& faces = layout.faces();
  const std::vector<std::array<Vec2, 3>> rest = layout.rest_triangles();
  Entries entries;
  entries.reserve(36 * faces.size());
  std::vector<Vec2> rhs(2 * count, Vec2{0.0, 0.0});
  // A u-v term between two vertices is the image's signed area along their edge, which the two faces
  // of an inner edge cancel (the energy is Dirichlet's less the area, and the area a boundary
  // integral); at a single vertex it is 0 in every face. Left out there, the matrix is the same to
  // rounding but u and v couple only on the rim: half the entries, and a sparser factor
  // (docs/decisions.md, "the conformal map's factor").
  const auto& piece_faces = layout.piece_faces();
  for (std::size_t f = 0; f < faces.size(); ++f) {
    std::array<bool, 3> rim_edge{};  // edge k, from corner k to k+1
    const auto& corners = layout.opened().faces[piece_faces[f]];
    for (auto h : mesh.fh_range(mesh.face_handle(static_cast<int>(piece_faces[f])))) {
      if (!h.opp().is_boundary()) continue;
      for (std::size_t k = 0; k < 3; ++k) {
        if (corners[k] == static_cast<std::uint32_t>(h.from().idx())) rim_edge[k] = true;
      }
    }
    const auto& z = rest[f];
    const double doubled = std::abs(doubled_signed_area(z[0], z[1], z[2]));
    if (!(doubled > 0)) continue;
    const double scale = 1.0 / std::sqrt(doubled);
    // The real and imaginary rows of sum_k W_k w_k over (u_0, v_0, u_1, v_1, u_2, v_2).
    std::array<double, 6> re{}, im{};
    for (std::size_t k = 0; k < 3; ++k) {
      const Vec2& from = z[(k + 1) % 3];
      const Vec2& to = z[(k + 2) % 3];
      const double a = (to[0] - from[0]) * scale, b = (to[1] - from[1]) * scale;
      re[2 * k] = a, re[2 * k + 1] = -b;
      im[2 * k] = b, im[2 * k + 1] = a;
    }
    for (std::size_t i = 0; i < 6; ++i) {
      const std::uint32_t row_vertex = faces[f][i / 2];
      if (unknown[row_vertex] == held) continue;
      const std::uint32_t row = 2 * unknown[row_vertex] + static_cast<std::uint32_t>(i % 2);
      for (std::size_t j = 0; j < 6; ++j) {
        if (i % 2 != j % 2) {
          const std::size_t p = i / 2, q = j / 2;
          if (p == q || !rim_edge[q == (p + 1) % 3 ? p : q]) continue;
        }
        const double value = re[i] * re[j] + im[i] * im[j];
        const std::uint32_t col_vertex = faces[f][j / 2];
        if (unknown[col_vertex] == held) {
          rhs[row][0] -= value * uv[col_vertex][j % 2];
        } else {
          entries.push_back({row, 2 * unknown[col_vertex] + static_cast<std::uint32_t>(j % 2), value});
        }
      }
    }
  }
  PlanarSolver solver(2 * count, entries, PlanarSolver::Storage::exact, PlanarSolver::Unknowns::point_coordinates);
  if (!solver.ok()) return false;
  solver.solve_in_place(rhs);  // the second column is 0 and stays so
  for (std::uint32_t v = 0; v < n; ++v) {
    if (unknown[v] != held) uv[v] = {rhs[2 * unknown[v]][0], rhs[2 * unknown[v] + 1][0]};
  }
  // At the piece's 3D area, counter-clockwise.
  double area_2d = 0.0, area_3d = 0.0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    area_2d += layout.signed_area(uv, faces[f]);
    area_3d += layout.rest_areas()[f];
  }
  if (!(std::abs(area_2d) > 0) || !std::isfinite(area_2d)) return false;
  const double factor = std::sqrt(area_3d / std::abs(area_2d));
  for (Vec2& q : uv) q = {factor * q[0], (area_2d < 0 ? -factor : factor) * q[1]};
  layout.uv = std::move(uv);
  return true;
}

}  // namespace flatcut::flattening
