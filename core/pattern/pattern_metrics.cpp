#include "core/pattern/pattern_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>

#include "core/pattern/grid_pairs.h"
#include "core/pattern/pattern_overlaps.h"
#include "core/mesh/vector_math.h"

namespace flatcut {
namespace {

// Whether segments ab and cd cross at a point inside both (touching or overlapping along a line does
// not count: outline edges meet their neighbours at shared corners).
bool segments_cross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double c_side = doubled_signed_area(a, b, c), d_side = doubled_signed_area(a, b, d);
  const double a_side = doubled_signed_area(c, d, a), b_side = doubled_signed_area(c, d, b);
  return ((c_side > 0 && d_side < 0) || (c_side < 0 && d_side > 0)) && ((a_side > 0 && b_side < 0) || (a_side < 0 && b_side > 0));
}

}  // namespace

// The candidates from a grid of cells the size of the mean outline edge.
std::vector<std::size_t> outline_crossings_by_piece(const OpenedMesh& opened, std::span<const Vec2> uv) {
  struct Edge {
    std::uint32_t a, b, piece;
  };
  const TriMesh& mesh = opened.topology;
  std::vector<Edge> edges;
  std::vector<PlaneBox> boxes;
  double length_sum = 0.0;
  for (auto e : mesh.edges()) {
    if (!e.is_boundary()) continue;
    const auto inner = e.h0().face().is_valid() ? e.h0() : e.h1();
    const Edge& edge = edges.emplace_back(Edge{static_cast<std::uint32_t>(e.v0().idx()), static_cast<std::uint32_t>(e.v1().idx()),
                                               opened.piece[static_cast<std::size_t>(inner.face().idx())]});
    const Vec2 &p = uv[edge.a], &q = uv[edge.b];
    boxes.push_back({std::min(p[0], q[0]), std::min(p[1], q[1]), std::max(p[0], q[0]), std::max(p[1], q[1])});
    length_sum += distance(p, q);
  }
  std::vector<std::size_t> crossings(opened.pieces.size(), 0);
  if (edges.size() < 2 || !(length_sum > 0)) return crossings;
  for_each_pair_sharing_a_cell(boxes, length_sum / static_cast<double>(edges.size()), [&](std::uint32_t i, std::uint32_t j) {
    const Edge &e = edges[i], &g = edges[j];
    if (e.piece != g.piece || e.a == g.a || e.a == g.b || e.b == g.a || e.b == g.b) return;
    if (segments_cross(uv[e.a], uv[e.b], uv[g.a], uv[g.b])) ++crossings[e.piece];
  });
  return crossings;
}

std::size_t count_outline_crossings(const OpenedMesh& opened, std::span<const Vec2> uv) {
  const std::vector<std::size_t> by_piece = outline_crossings_by_piece(opened, uv);
  return std::accumulate(by_piece.begin(), by_piece.end(), std::size_t{0});
}

PatternMetrics measure_pattern(const MeshGraph& graph, const CutGraph& cut, const OpenedMesh& opened,
                               std::span<const Vec3> positions, std::span<const Vec2> uv, bool with_overlap_share) {
  PatternMetrics metrics;
  const std::size_t face_count = opened.faces.size();
  metrics.face_area_ratio.resize(face_count);
  metrics.face_max_strain.assign(face_count, 0.0);
  metrics.face_flipped.assign(face_count, false);
  double area_3d_total = 0.0, area_error = 0.0, l2_sum = 0.0;
  for (std::size_t f = 0; f < face_count; ++f) {
    const auto& c = opened.faces[f];
    const Vec3 &p0 = positions[c[0]], &p1 = positions[c[1]], &p2 = positions[c[2]];
    const Vec3 e1 = minus(p1, p0), e2 = minus(p2, p0);
    const double area_3d = 0.5 * doubled_area(p0, p1, p2);
    const Vec2 &q0 = uv[c[0]], &q1 = uv[c[1]], &q2 = uv[c[2]];
    const double signed_area_2d = 0.5 * doubled_signed_area(q0, q1, q2);
    metrics.face_flipped[f] = signed_area_2d <= 0.0;
    metrics.flipped_triangles += metrics.face_flipped[f] ? 1 : 0;
    const double area_2d = std::abs(signed_area_2d);
    area_3d_total += area_3d;
    area_error += std::abs(area_2d - area_3d);
    metrics.face_area_ratio[f] = area_3d > 0 ? area_2d / area_3d : 0.0;
    // Sander's stretch: the Jacobian of pattern -> surface, S_s and S_t (columns), from the 2D corners.
    if (signed_area_2d != 0.0) {
      const double a2 = 2 * signed_area_2d;
      Vec3 ss{}, st{};
      for (int k = 0; k < 3; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        ss[kk] = (e1[kk] * (q2[1] - q0[1]) - e2[kk] * (q1[1] - q0[1])) / a2;
        st[kk] = (e2[kk] * (q1[0] - q0[0]) - e1[kk] * (q2[0] - q0[0])) / a2;
      }
      const double a = ss[0] * ss[0] + ss[1] * ss[1] + ss[2] * ss[2];
      const double b = ss[0] * st[0] + ss[1] * st[1] + ss[2] * st[2];
      const double cc = st[0] * st[0] + st[1] * st[1] + st[2] * st[2];
      const double root = std::sqrt(std::max(0.0, (a - cc) * (a - cc) + 4 * b * b));
      const double largest = std::sqrt(std::max(0.0, 0.5 * (a + cc + root)));
      l2_sum += 0.5 * (a + cc) * area_3d;
      metrics.stretch_linf = std::max(metrics.stretch_linf, largest);
    } else {
      metrics.stretch_linf = INFINITY;
    }
  }
  metrics.area_distortion = area_3d_total > 0 ? area_error / area_3d_total : 0.0;
  metrics.stretch_l2 = area_3d_total > 0 ? std::sqrt(l2_sum / area_3d_total) : 0.0;

  const TriMesh& mesh = opened.topology;
  double length_total = 0.0, length_error = 0.0;
  for (auto e : mesh.edges()) {
    const auto a = static_cast<std::uint32_t>(e.v0().idx()), b = static_cast<std::uint32_t>(e.v1().idx());
    const double l3 = distance(positions[a], positions[b]);
    const double l2 = distance(uv[a], uv[b]);
    const double strain = l3 > 0 ? std::abs(l2 - l3) / l3 : 0.0;
    length_total += l3;
    length_error += std::abs(l2 - l3);
    metrics.max_edge_strain = std::max(metrics.max_edge_strain, strain);
    for (auto h : {e.h0(), e.h1()}) {
      if (h.face().is_valid()) {
        auto& face_strain = metrics.face_max_strain[static_cast<std::size_t>(h.face().idx())];
        face_strain = std::max(face_strain, strain);
      }
    }
  }
  metrics.edge_length_distortion = length_total > 0 ? length_error / length_total : 0.0;
  metrics.outline_crossings = count_outline_crossings(opened, uv);
  if (with_overlap_share) metrics.overlap_share = overlap_share_of(metrics, opened, uv);

  // Seam sides: an edge a -> b of a seam has a face on each side; the face that runs a -> b is on the
  // left. Its opened copies of a and b give that side's 2D length.
  // An edge's faces are visited one after the other, so its two copies' lengths are paired as they
  // come (an edge on the boundary has one).
  for (const Seam& seam : cut.seams) {
    SeamSides sides;
    std::pair<std::uint32_t, std::uint32_t> edge{UINT32_MAX, UINT32_MAX};
    double edge_left = -1.0, edge_right = -1.0;
    for_each_seam_face(graph, seam, [&](std::uint32_t f, std::size_t at_a, std::size_t at_b, bool on_left) {
      const double length = distance(uv[opened.faces[f][at_a]], uv[opened.faces[f][at_b]]);
      (on_left ? sides.left : sides.right) += length;
      const std::pair<std::uint32_t, std::uint32_t> visited{graph.faces[f][at_a], graph.faces[f][at_b]};
      if (visited != edge) edge = visited, edge_left = edge_right = -1.0;
      (on_left ? edge_left : edge_right) = length;
      if (edge_left >= 0.0 && edge_right >= 0.0) {
        sides.largest_edge_difference = std::max(sides.largest_edge_difference, std::abs(edge_left - edge_right));
      }
    });
    sides.difference = std::abs(sides.left - sides.right);
    metrics.seam_sides.push_back(sides);
  }
  return metrics;
}

double overlap_share_of(const PatternMetrics& metrics, const OpenedMesh& opened, std::span<const Vec2> uv) {
  if (metrics.flipped_triangles == 0 && metrics.outline_crossings == 0) return 0.0;
  return overlap_share(opened, uv);
}

}  // namespace flatcut
