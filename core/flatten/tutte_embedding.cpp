#include "core/flatten/tutte_embedding.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <utility>

namespace flatcut::flattening {
namespace {

// `uv` with every free vertex at the average of its neighbours and the others held: Tutte's embedding
// of the free part inside the held part (one sparse solve); nothing if the solve fails.
std::optional<std::vector<Vec2>> averaged(const PieceLayout& layout, std::vector<Vec2> uv, const std::vector<bool>& is_free) {
  std::vector<std::uint32_t> unknown(layout.vertex_count(), held);
  std::uint32_t count = 0;
  for (std::size_t v = 0; v < layout.vertex_count(); ++v) {
    if (is_free[v]) unknown[v] = count++;
  }
  if (count == 0) return uv;
  Entries entries;
  entries.reserve(12 * layout.faces().size());
  std::vector<Vec2> rhs(count, {0.0, 0.0});
  for (const auto& face : layout.faces()) {
    for (int k = 0; k < 3; ++k) {
      // Each directed face edge i -> j adds j to i's neighbours; interior edges come from both faces,
      // boundary edges from one, so interior neighbours count twice and boundary ones once: the weights
      // stay positive, which is all the embedding theorem needs.
      const std::uint32_t i = face[static_cast<std::size_t>(k)], j = face[static_cast<std::size_t>((k + 1) % 3)];
      for (const auto& [a, b] : {std::pair{i, j}, std::pair{j, i}}) {
        if (unknown[a] == held) continue;
        entries.push_back({unknown[a], unknown[a], 1.0});
        if (unknown[b] != held) {
          entries.push_back({unknown[a], unknown[b], -1.0});
        } else {
          rhs[unknown[a]][0] += uv[b][0];
          rhs[unknown[a]][1] += uv[b][1];
        }
      }
    }
  }
  PlanarSolver solver(count, entries);
  if (!solver.ok()) return std::nullopt;
  solver.solve_in_place(rhs);
  for (std::size_t v = 0; v < layout.vertex_count(); ++v) {
    if (unknown[v] != held) uv[v] = rhs[unknown[v]];
  }
  return uv;
}

}  // namespace

bool embed_in_circle(PieceLayout& layout) {
  const std::vector<std::uint32_t> loop = layout.boundary_loop();
  std::vector<double> arc(loop.size() + 1, 0.0);
  for (std::size_t i = 0; i < loop.size(); ++i) {
    arc[i + 1] = arc[i] + distance(layout.position(loop[i]), layout.position(loop[(i + 1) % loop.size()]));
  }
  const double perimeter = arc.back(), radius = perimeter / (2 * std::numbers::pi);
  std::vector<Vec2> circle = layout.uv;
  std::vector<bool> on_boundary(layout.vertex_count(), false);
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const double angle = 2 * std::numbers::pi * arc[i] / perimeter;
    circle[layout.local(loop[i])] = {radius * std::cos(angle), radius * std::sin(angle)};
    on_boundary[layout.local(loop[i])] = true;
  }
  std::vector<bool> interior(layout.vertex_count());
  for (std::size_t v = 0; v < layout.vertex_count(); ++v) interior[v] = !on_boundary[v];
  std::optional<std::vector<Vec2>> embedded = averaged(layout, std::move(circle), interior);
  if (!embedded) return false;
  layout.uv = std::move(*embedded);
  // The loop may run either way round: mirror if the faces came out clockwise.
  double signed_area = 0.0;
  for (const auto& face : layout.faces()) signed_area += layout.signed_area(layout.uv, face);
  if (signed_area < 0) {
    for (Vec2& q : layout.uv) q[1] = -q[1];
  }
  return true;
}

}  // namespace flatcut::flattening
