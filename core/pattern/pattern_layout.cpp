#include "core/pattern/pattern_layout.h"

#include <algorithm>
#include <cfloat>
#include <cmath>

namespace flatcut {

void lay_out_pieces(const OpenedMesh& opened, std::vector<Vec2>& uv, const LayoutOptions& options) {
  const std::size_t piece_count = opened.pieces.size();
  std::vector<std::vector<std::uint32_t>> vertices_of(piece_count);
  {
    std::vector<bool> seen(uv.size(), false);
    for (std::size_t f = 0; f < opened.faces.size(); ++f) {
      for (std::uint32_t v : opened.faces[f]) {
        if (!seen[v]) vertices_of[opened.piece[f]].push_back(v);
        seen[v] = true;
      }
    }
  }
  std::vector<std::array<double, 4>> boxes(piece_count);  // min x, min y, max x, max y after turning
  double largest = 0.0;
  for (std::size_t p = 0; p < piece_count; ++p) {
    const auto& vertices = vertices_of[p];
    double cx = 0, cy = 0;
    for (std::uint32_t v : vertices) cx += uv[v][0], cy += uv[v][1];
    cx /= static_cast<double>(vertices.size());
    cy /= static_cast<double>(vertices.size());
    double sxx = 0, sxy = 0, syy = 0;
    for (std::uint32_t v : vertices) {
      const double x = uv[v][0] - cx, y = uv[v][1] - cy;
      sxx += x * x, sxy += x * y, syy += y * y;
    }
    const double angle = 0.5 * std::atan2(2 * sxy, sxx - syy);  // of the principal axis
    const double c = std::cos(-angle), s = std::sin(-angle);
    std::array<double, 4> box{DBL_MAX, DBL_MAX, -DBL_MAX, -DBL_MAX};
    for (std::uint32_t v : vertices) {
      const double x = uv[v][0] - cx, y = uv[v][1] - cy;
      uv[v] = {c * x - s * y, s * x + c * y};
      box = {std::min(box[0], uv[v][0]), std::min(box[1], uv[v][1]), std::max(box[2], uv[v][0]), std::max(box[3], uv[v][1])};
    }
    boxes[p] = box;
    largest = std::max({largest, box[2] - box[0], box[3] - box[1]});
  }
  double x = 0.0;
  for (std::size_t p = 0; p < piece_count; ++p) {
    for (std::uint32_t v : vertices_of[p]) uv[v] = {uv[v][0] - boxes[p][0] + x, uv[v][1] - boxes[p][1]};
    x += boxes[p][2] - boxes[p][0] + std::max(options.gap_ratio * largest, options.min_gap);
  }
}

}  // namespace flatcut
