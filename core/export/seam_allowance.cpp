#include "core/export/seam_allowance.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <optional>

#include <polyclipping/clipper.hpp>

namespace flatcut {

namespace {

using Triangle = std::array<Vec2, 3>;

// Clipper works on integers: the pattern spread over +-5e8, inside the range where its arithmetic
// stays in 64 bits (loRange, 2^30), a resolution of 2e-9 of the pattern's size.
struct IntegerGrid {
  double scale = 0.0;
  ClipperLib::IntPoint operator()(const Vec2& p) const { return {std::llround(p[0] * scale), std::llround(p[1] * scale)}; }
};

std::optional<IntegerGrid> grid_for(std::span<const std::vector<Vec2>> sew_loops, std::span<const Triangle> covered, double widest,
                                    double miter_limit) {
  double largest = 0.0;
  for (const auto& loop : sew_loops) {
    for (const Vec2& p : loop) largest = std::max({largest, std::abs(p[0]), std::abs(p[1])});
  }
  for (const Triangle& t : covered) {
    for (const Vec2& p : t) largest = std::max({largest, std::abs(p[0]), std::abs(p[1])});
  }
  const double reach = largest + widest * std::max(miter_limit, 1.0) * 2;
  if (!(reach > 0.0) || !std::isfinite(reach)) return std::nullopt;
  return IntegerGrid{5e8 / reach};
}

// The area the sew loops enclose (non-zero winding: a hole runs against its piece, whichever way the
// piece lies) and the covered triangles, which Clipper returns with outer loops positive, as its
// offsetting wants them.
ClipperLib::Paths enclosed_area(std::span<const std::vector<Vec2>> sew_loops, std::span<const Triangle> covered, const IntegerGrid& grid) {
  ClipperLib::Paths paths;
  for (const auto& loop : sew_loops) {
    ClipperLib::Path& path = paths.emplace_back();
    for (const Vec2& p : loop) path.push_back(grid(p));
  }
  for (const Triangle& t : covered) {
    ClipperLib::Path& path = paths.emplace_back();
    for (const Vec2& p : t) path.push_back(grid(p));
    if (!ClipperLib::Orientation(path)) ClipperLib::ReversePath(path);
  }
  ClipperLib::Clipper clipper;
  clipper.AddPaths(paths, ClipperLib::ptSubject, true);
  ClipperLib::Paths area;
  clipper.Execute(ClipperLib::ctUnion, area, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  return area;
}

double cross(const Vec2& a, const Vec2& b) { return a[0] * b[1] - a[1] * b[0]; }
Vec2 moved(const Vec2& p, double by, const Vec2& direction) { return {p[0] + by * direction[0], p[1] + by * direction[1]}; }

std::vector<std::vector<Vec2>> loops_of(const ClipperLib::Paths& paths, const IntegerGrid& grid) {
  std::vector<std::vector<Vec2>> loops;
  for (const ClipperLib::Path& path : paths) {
    std::vector<Vec2>& loop = loops.emplace_back();
    for (const ClipperLib::IntPoint& p : path) loop.push_back({static_cast<double>(p.X) / grid.scale, static_cast<double>(p.Y) / grid.scale});
  }
  return loops;
}

}  // namespace

std::vector<std::vector<Vec2>> cut_line(std::span<const std::vector<Vec2>> sew_loops, const SeamAllowance& allowance,
                                        std::span<const Triangle> covered) {
  const auto grid = grid_for(sew_loops, covered, allowance.width, allowance.miter_limit);
  if (!grid) return {};
  const ClipperLib::Paths area = enclosed_area(sew_loops, covered, *grid);
  if (area.empty()) return {};
  ClipperLib::Paths offset = area;
  if (allowance.width > 0.0) {
    ClipperLib::ClipperOffset offsetter(allowance.miter_limit);
    offsetter.AddPaths(area, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
    offsetter.Execute(offset, allowance.width * grid->scale);
  }
  return loops_of(offset, *grid);
}

std::vector<std::vector<Vec2>> cut_line(std::span<const std::vector<Vec2>> sew_loops, std::span<const std::vector<double>> widths,
                                        double miter_limit, std::span<const Triangle> covered) {
  double widest = 0.0, narrowest = DBL_MAX;
  for (const auto& loop : widths) {
    for (double w : loop) widest = std::max(widest, w), narrowest = std::min(narrowest, w);
  }
  if (widest == narrowest || widest == 0.0) return cut_line(sew_loops, {.width = widest, .miter_limit = miter_limit}, covered);
  const auto grid = grid_for(sew_loops, covered, widest, miter_limit);
  if (!grid) return {};
  const ClipperLib::Paths area = enclosed_area(sew_loops, covered, *grid);
  if (area.empty()) return {};
  // Which way is out: the loops' signed areas summed are positive when the piece runs
  // counter-clockwise (its holes the other way), and then out is on each edge's right.
  double twice_area = 0.0;
  for (const auto& loop : sew_loops) {
    for (std::size_t i = 0; i < loop.size(); ++i) twice_area += cross(loop[i], loop[(i + 1) % loop.size()]);
  }
  const double out = twice_area >= 0.0 ? 1.0 : -1.0;
  // The strip each edge's width covers outside it, and at every outward corner the piece between the
  // two strips, each added counter-clockwise so that the non-zero union fills them all.
  ClipperLib::Paths pieces = area;
  if (!covered.empty() && narrowest > 0.0) {
    // The covered triangles, off the sew loops, grown by the narrowest width.
    ClipperLib::Paths grown;
    ClipperLib::ClipperOffset offsetter(miter_limit);
    offsetter.AddPaths(enclosed_area({}, covered, *grid), ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
    offsetter.Execute(grown, narrowest * grid->scale);
    pieces.insert(pieces.end(), grown.begin(), grown.end());
  }
  const auto add = [&](std::initializer_list<Vec2> corners) {
    ClipperLib::Path& path = pieces.emplace_back();
    for (const Vec2& p : corners) path.push_back((*grid)(p));
    if (!ClipperLib::Orientation(path)) ClipperLib::ReversePath(path);
  };
  for (std::size_t l = 0; l < sew_loops.size(); ++l) {
    const auto& loop = sew_loops[l];
    const std::size_t n = loop.size();
    if (n < 3) continue;
    std::vector<Vec2> along(n), normal(n);  // per edge its unit direction and its outward normal
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 d{loop[(i + 1) % n][0] - loop[i][0], loop[(i + 1) % n][1] - loop[i][1]};
      const double length = std::hypot(d[0], d[1]);
      along[i] = length > 0.0 ? Vec2{d[0] / length, d[1] / length} : Vec2{0.0, 0.0};
      normal[i] = {out * along[i][1], -out * along[i][0]};
    }
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2 &a = loop[i], &b = loop[(i + 1) % n];
      const double w = widths[l][i];
      if (w > 0.0) add({a, b, moved(b, w, normal[i]), moved(a, w, normal[i])});
      // The corner at b, between edge i and the next.
      const std::size_t j = (i + 1) % n;
      const double v = widths[l][j];
      const double turn = out * cross(along[i], along[j]);
      if (turn <= 0.0 || (w == 0.0 && v == 0.0)) continue;  // inward (the strips overlap) or straight on
      const Vec2 from = moved(b, w, normal[i]), to = moved(b, v, normal[j]);
      // The offset lines n_i . x = w and n_j . x = v (from b) cross at x, solved by Cramer's rule.
      const double det = cross(normal[i], normal[j]);
      const Vec2 x{(w * normal[j][1] - v * normal[i][1]) / det, (v * normal[i][0] - w * normal[j][0]) / det};
      if (std::hypot(x[0], x[1]) <= miter_limit * std::max(w, v)) {
        add({b, from, moved(b, 1.0, x), to});
      } else {
        add({b, from, to});
      }
    }
  }
  ClipperLib::Clipper clipper;
  clipper.AddPaths(pieces, ClipperLib::ptSubject, true);
  ClipperLib::Paths cut;
  clipper.Execute(ClipperLib::ctUnion, cut, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  return loops_of(cut, *grid);
}

}  // namespace flatcut
