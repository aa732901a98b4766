#include "core/export/pattern_drawing.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

#include "core/export/seam_allowance.h"
#include "core/pattern/seam_notches.h"

namespace flatcut {
namespace {

double distance_to_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab{b[0] - a[0], b[1] - a[1]};
  const double squared = ab[0] * ab[0] + ab[1] * ab[1];
  const double t = squared > 0.0 ? std::clamp(((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / squared, 0.0, 1.0) : 0.0;
  return std::hypot(p[0] - a[0] - t * ab[0], p[1] - a[1] - t * ab[1]);
}

// Per piece, the segments of its sew lines.
std::vector<std::vector<std::array<Vec2, 2>>> rims_of(const PatternDrawing& drawing) {
  std::vector<std::vector<std::array<Vec2, 2>>> rims(drawing.view.opened.pieces.size());
  for (std::size_t l = 0; l < drawing.loops.size(); ++l) {
    const auto& loop = drawing.loops[l];
    for (std::size_t i = 0; i < loop.size(); ++i) {
      rims[drawing.loop_piece[l]].push_back({drawing.view.uv[loop[i]], drawing.view.uv[loop[(i + 1) % loop.size()]]});
    }
  }
  return rims;
}

// Each piece's label where the piece is widest: of the centroids of its largest triangles (a
// sample, to stay linear in its outline), the one farthest from its outline; sized to fit there.
std::vector<PieceLabel> piece_labels(const PatternDrawing& drawing, const std::vector<std::vector<std::array<Vec2, 2>>>& rims) {
  constexpr std::size_t sampled_faces = 64;
  const PatternView& pattern = drawing.view;
  const std::size_t piece_count = pattern.opened.pieces.size();
  std::vector<std::vector<std::pair<double, Vec2>>> candidates(piece_count);  // (area, centroid)
  for (std::size_t f = 0; f < pattern.opened.faces.size(); ++f) {
    const auto& c = pattern.opened.faces[f];
    const Vec2 &a = pattern.uv[c[0]], &b = pattern.uv[c[1]], &d = pattern.uv[c[2]];
    const double area = std::abs((b[0] - a[0]) * (d[1] - a[1]) - (b[1] - a[1]) * (d[0] - a[0])) / 2;
    candidates[pattern.opened.piece[f]].push_back({area, {(a[0] + b[0] + d[0]) / 3, (a[1] + b[1] + d[1]) / 3}});
  }
  std::vector<PieceLabel> labels;
  for (std::size_t piece = 0; piece < piece_count; ++piece) {
    auto& mine = candidates[piece];
    const std::size_t kept = std::min(sampled_faces, mine.size());
    std::partial_sort(mine.begin(), mine.begin() + static_cast<std::ptrdiff_t>(kept), mine.end(),
                      [](const auto& x, const auto& y) { return x.first > y.first; });
    PieceLabel label{{0.0, 0.0}, 0.0, {drawing.piece_name(piece), "cut 1"}};
    if (!pattern.job.empty()) label.lines.push_back(pattern.job);
    label.lines.push_back(pattern.units);
    double widest = -1.0;
    for (std::size_t i = 0; i < kept; ++i) {
      double nearest = DBL_MAX;
      for (const auto& [a, b] : rims[piece]) nearest = std::min(nearest, distance_to_segment(mine[i].second, a, b));
      if (nearest > widest) widest = nearest, label.at = mine[i].second;
    }
    // The lines, 1.2 heights apart, within the circle of radius `widest` around the anchor.
    label.height = std::max(widest, 0.0) * 2 / (1.2 * static_cast<double>(label.lines.size()) + 1);
    labels.push_back(std::move(label));
  }
  return labels;
}

// The run of the vertical through `at` between the nearest outline crossings either side of it, a
// tenth shorter at each end; `at` alone where the outline does not enclose it.
std::array<Vec2, 2> grain_line(const Vec2& at, const std::vector<std::array<Vec2, 2>>& rim) {
  double below = -DBL_MAX, above = DBL_MAX;
  for (const auto& [a, b] : rim) {
    if ((a[0] > at[0]) == (b[0] > at[0])) continue;  // half-open, so a corner on the line counts once
    const double y = a[1] + (at[0] - a[0]) / (b[0] - a[0]) * (b[1] - a[1]);
    if (y <= at[1]) below = std::max(below, y);
    if (y >= at[1]) above = std::min(above, y);
  }
  if (below == -DBL_MAX || above == DBL_MAX) return {at, at};
  const double trim = 0.1 * (above - below);
  return {Vec2{at[0], below + trim}, Vec2{at[0], above - trim}};
}

// A piece's outline in its own frame: centred on its area's centroid, its principal axes along x and
// y (the major one along x), and the piece's area and outline length.
struct PieceShape {
  std::vector<Vec2> outline;
  double area = 0.0, length = 0.0;
};

PieceShape shape_of(const std::vector<Vec2>& loop) {
  PieceShape shape;
  double cx = 0.0, cy = 0.0, twice = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec2 &a = loop[i], &b = loop[(i + 1) % loop.size()];
    const double cross = a[0] * b[1] - b[0] * a[1];
    twice += cross;
    cx += (a[0] + b[0]) * cross, cy += (a[1] + b[1]) * cross;
    shape.length += std::hypot(b[0] - a[0], b[1] - a[1]);
  }
  if (twice == 0.0) return shape;
  cx /= 3 * twice, cy /= 3 * twice;
  shape.area = std::abs(twice) / 2;
  // The second moments of the outline's corners (enough to orient it; sampled evenly by the mesh).
  double xx = 0.0, xy = 0.0, yy = 0.0;
  for (const Vec2& q : loop) xx += (q[0] - cx) * (q[0] - cx), xy += (q[0] - cx) * (q[1] - cy), yy += (q[1] - cy) * (q[1] - cy);
  const double angle = 0.5 * std::atan2(2 * xy, xx - yy), c = std::cos(angle), s = std::sin(angle);
  for (const Vec2& q : loop) shape.outline.push_back({c * (q[0] - cx) + s * (q[1] - cy), -s * (q[0] - cx) + c * (q[1] - cy)});
  return shape;
}

// The farthest any corner of `a` lies from `b`'s outline, each corner of `a` first taken through
// (x, y) -> (sx x, sy y).
double farthest_corner(const std::vector<Vec2>& a, const std::vector<Vec2>& b, double sx, double sy) {
  double farthest = 0.0;
  for (const Vec2& q : a) {
    const Vec2 p{sx * q[0], sy * q[1]};
    double nearest = DBL_MAX;
    for (std::size_t i = 0; i < b.size(); ++i) nearest = std::min(nearest, distance_to_segment(p, b[i], b[(i + 1) % b.size()]));
    farthest = std::max(farthest, nearest);
  }
  return farthest;
}

// Pieces that are mirror images of each other, each paired with the first such one.
std::vector<std::optional<std::size_t>> mirrored_pieces(const PatternDrawing& drawing) {
  const std::size_t piece_count = drawing.view.opened.pieces.size();
  std::vector<PieceShape> shapes(piece_count);
  for (std::size_t l = 0; l < drawing.loops.size(); ++l) {
    PieceShape shape = shape_of(drawing.sew_loop(l));
    if (shape.area > shapes[drawing.loop_piece[l]].area) shapes[drawing.loop_piece[l]] = std::move(shape);
  }
  std::vector<std::optional<std::size_t>> mirror(piece_count);
  const auto close = [](double a, double b) { return std::abs(a - b) <= 0.005 * std::max(a, b); };
  for (std::size_t a = 0; a < piece_count; ++a) {
    for (std::size_t b = a + 1; b < piece_count && !mirror[a]; ++b) {
      if (mirror[b] || !(shapes[a].area > 0.0) || !close(shapes[a].area, shapes[b].area) || !close(shapes[a].length, shapes[b].length)) continue;
      // Mirrored: one of the two frames that flip one axis lays b over a; neither of those that flip
      // none or both may (a piece that is its own mirror image pairs as congruent, not as mirrored).
      const double size = 0.01 * std::sqrt(shapes[a].area);
      const auto fits = [&](double sx, double sy) {
        return farthest_corner(shapes[a].outline, shapes[b].outline, sx, sy) <= size &&
               farthest_corner(shapes[b].outline, shapes[a].outline, sx, sy) <= size;
      };
      if ((fits(1, -1) || fits(-1, 1)) && !fits(1, 1) && !fits(-1, -1)) mirror[a] = b, mirror[b] = a;
    }
  }
  return mirror;
}

}  // namespace

std::vector<Vec2> PatternDrawing::sew_loop(std::size_t loop) const {
  std::vector<Vec2> corners;
  corners.reserve(loops[loop].size());
  for (std::uint32_t v : loops[loop]) corners.push_back(view.uv[v]);
  return corners;
}

PatternDrawing::PatternDrawing(const PatternView& pattern) : view(pattern) {
  const TriMesh& mesh = pattern.opened.topology;
  // Per seam its allowance (its own, or seam_allowance), and per mesh edge on a seam, which seam.
  std::vector<double> seam_allowance(pattern.cut.seams.size(), pattern.seam_allowance);
  for (const auto& [k, width] : pattern.seam_allowances) {
    if (k < seam_allowance.size()) seam_allowance[k] = width;
  }
  std::vector<std::uint32_t> seam_of_edge(pattern.graph.edge_count(), UINT32_MAX);
  for (std::uint32_t k = 0; k < pattern.cut.seams.size(); ++k) {
    const auto& path = pattern.cut.seams[k].vertices;
    for (std::size_t i = 1; i < path.size(); ++i) seam_of_edge[pattern.graph.edge_between(path[i - 1], path[i])] = k;
  }
  const double hem_allowance = pattern.hem_allowance.value_or(pattern.seam_allowance);
  auto edge_of = [&](std::uint32_t a, std::uint32_t b) {
    return pattern.graph.edge_between(pattern.opened.source_vertex[a], pattern.opened.source_vertex[b]);
  };
  auto is_seam = [&](std::uint32_t edge) { return edge != no_edge && pattern.cut.seam_edge[edge]; };
  auto allowance_of = [&](std::uint32_t edge) {
    if (!is_seam(edge)) return hem_allowance;
    return seam_of_edge[edge] != UINT32_MAX ? seam_allowance[seam_of_edge[edge]] : pattern.seam_allowance;
  };
  std::vector<bool> seen(mesh.n_halfedges(), false);
  for (auto h : mesh.halfedges()) {
    if (!h.is_boundary() || seen[static_cast<std::size_t>(h.idx())]) continue;
    loops.emplace_back();
    loop_piece.push_back(pattern.opened.piece[static_cast<std::size_t>(h.opp().face().idx())]);
    for (auto walk = h; !seen[static_cast<std::size_t>(walk.idx())]; walk = walk.next()) {
      seen[static_cast<std::size_t>(walk.idx())] = true;
      const auto a = static_cast<std::uint32_t>(walk.from().idx()), b = static_cast<std::uint32_t>(walk.to().idx());
      loops.back().push_back(a);
      const std::uint32_t edge = edge_of(a, b);
      edges.push_back({a, b, is_seam(edge)});
      edge_allowance.push_back(allowance_of(edge));
      has_allowance = has_allowance || edge_allowance.back() > 0.0;
    }
  }
  const std::size_t piece_count = pattern.opened.pieces.size();
  cut_lines.resize(piece_count);
  if (has_allowance) {
    std::vector<std::vector<std::vector<Vec2>>> sew_loops(piece_count);
    std::vector<std::vector<std::vector<double>>> widths(piece_count);
    for (std::size_t l = 0, e = 0; l < loops.size(); e += loops[l].size(), ++l) {
      sew_loops[loop_piece[l]].push_back(sew_loop(l));
      widths[loop_piece[l]].emplace_back(edge_allowance.begin() + static_cast<std::ptrdiff_t>(e),
                                         edge_allowance.begin() + static_cast<std::ptrdiff_t>(e + loops[l].size()));
    }
    std::vector<std::vector<std::array<Vec2, 3>>> flipped(piece_count);
    for (std::size_t f = 0; f < pattern.opened.faces.size(); ++f) {
      const auto& c = pattern.opened.faces[f];
      const std::array<Vec2, 3> t{pattern.uv[c[0]], pattern.uv[c[1]], pattern.uv[c[2]]};
      if (doubled_signed_area(t[0], t[1], t[2]) < 0) flipped[pattern.opened.piece[f]].push_back(t);
    }
    for (std::size_t piece = 0; piece < piece_count; ++piece) {
      cut_lines[piece] = cut_line(sew_loops[piece], widths[piece], SeamAllowance{}.miter_limit, flipped[piece]);
    }
  }
  const std::vector<SeamNotches> seams = seam_notches(pattern.graph, pattern.cut, pattern.opened, pattern.uv, pattern.notch_spacing);
  for (std::size_t k = 0; k < seams.size(); ++k) {
    for (const SideNotches* side : {&seams[k].left, &seams[k].right}) {
      for (std::size_t i = 0; i < side->points.size(); ++i) {
        notches.push_back({side->points[i], side->outward[i], side->piece[i], seam_allowance[k]});
      }
    }
  }
  const auto rims = rims_of(*this);
  labels = piece_labels(*this, rims);
  mirror_of = mirrored_pieces(*this);
  for (std::size_t piece = 0; piece < piece_count; ++piece) {
    if (mirror_of[piece]) labels[piece].lines[1] = "cut 1, pair with " + piece_name(*mirror_of[piece]) + " mirrored";
  }
  for (std::size_t piece = 0; piece < piece_count; ++piece) grain_lines.push_back(grain_line(labels[piece].at, rims[piece]));
  low = {DBL_MAX, DBL_MAX}, high = {-DBL_MAX, -DBL_MAX};
  auto take = [&](const Vec2& q) {
    low = {std::min(low[0], q[0]), std::min(low[1], q[1])};
    high = {std::max(high[0], q[0]), std::max(high[1], q[1])};
  };
  for (const Vec2& q : pattern.uv) take(q);
  for (const auto& piece : cut_lines) {
    for (const auto& loop : piece) std::for_each(loop.begin(), loop.end(), take);
  }
  if (low[0] > high[0]) low = high = {0.0, 0.0};
}

std::optional<double> millimetres_per_unit(std::string_view units) {
  constexpr std::pair<std::string_view, double> unit_lengths[] = {{"mm", 1.0}, {"cm", 10.0}, {"m", 1000.0}, {"in", 25.4}};
  for (const auto& [unit, length] : unit_lengths) {
    if (units == unit) return length;
  }
  return std::nullopt;
}

std::vector<std::array<Vec2, 2>> notch_marks(const PatternDrawing& drawing) {
  std::vector<std::array<Vec2, 2>> marks;
  for (const Notch& notch : drawing.notches) {
    if (!(notch.allowance > 0.0)) continue;
    const double length = notch.allowance / 2;
    marks.push_back({notch.at, Vec2{notch.at[0] + length * notch.outward[0], notch.at[1] + length * notch.outward[1]}});
  }
  return marks;
}

}  // namespace flatcut
