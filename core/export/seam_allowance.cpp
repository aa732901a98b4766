#include "core/export/seam_allowance.h"

#include <algorithm>
#include <cmath>

#include <polyclipping/clipper.hpp>

namespace flatcut {

std::vector<std::vector<Vec2>> cut_line(std::span<const std::vector<Vec2>> sew_loops, const SeamAllowance& allowance) {
  double largest = 0.0;
  for (const auto& loop : sew_loops) {
    for (const Vec2& p : loop) largest = std::max({largest, std::abs(p[0]), std::abs(p[1])});
  }
  const double reach = largest + allowance.width * std::max(allowance.miter_limit, 1.0) * 2;
  if (!(reach > 0.0) || !std::isfinite(reach)) return {};
  // Clipper works on integers: the pattern spread over +-5e8, inside the range where its arithmetic
  // stays in 64 bits (loRange, 2^30), a resolution of 2e-9 of the pattern's size.
  const double scale = 5e8 / reach;
  ClipperLib::Paths paths;
  for (const auto& loop : sew_loops) {
    ClipperLib::Path path;
    for (const Vec2& p : loop) path.emplace_back(std::llround(p[0] * scale), std::llround(p[1] * scale));
    paths.push_back(std::move(path));
  }
  // The area the sew loops enclose (non-zero winding: a hole runs against its piece, whichever way the
  // piece lies), which Clipper returns with outer loops positive, as its offsetting wants them.
  ClipperLib::Clipper clipper;
  clipper.AddPaths(paths, ClipperLib::ptSubject, true);
  ClipperLib::Paths area;
  clipper.Execute(ClipperLib::ctUnion, area, ClipperLib::pftNonZero, ClipperLib::pftNonZero);
  if (area.empty()) return {};
  ClipperLib::Paths offset = area;
  if (allowance.width > 0.0) {
    ClipperLib::ClipperOffset offsetter(allowance.miter_limit);
    offsetter.AddPaths(area, ClipperLib::jtMiter, ClipperLib::etClosedPolygon);
    offsetter.Execute(offset, allowance.width * scale);
  }
  std::vector<std::vector<Vec2>> loops;
  for (const ClipperLib::Path& path : offset) {
    std::vector<Vec2>& loop = loops.emplace_back();
    for (const ClipperLib::IntPoint& p : path) loop.push_back({static_cast<double>(p.X) / scale, static_cast<double>(p.Y) / scale});
  }
  return loops;
}

}  // namespace flatcut
