// Pairs of boxes in the plane that may intersect, through a uniform grid: the candidates of the
// pattern's overlap and outline-crossing tests, which would otherwise test every pair.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace flatcut {

struct PlaneBox {
  double x_low, y_low, x_high, y_high;
};

// Calls visit(i, j), i < j, once for every pair of boxes that cover a common cell of a grid of square
// cells of side `cell` (> 0): in the first cell, by rows then columns, that both cover. Boxes of about
// a cell each keep the pairs near the ones that truly intersect.
template <class Visit>
void for_each_pair_sharing_a_cell(std::span<const PlaneBox> boxes, double cell, Visit&& visit) {
  struct CellRange {
    std::int64_t x0, y0, x1, y1;
  };
  const auto cell_of = [cell](double x) { return static_cast<std::int64_t>(std::floor(x / cell)); };
  const auto key = [](std::int64_t x, std::int64_t y) {
    return (static_cast<std::uint64_t>(x) << 32) ^ (static_cast<std::uint64_t>(y) & 0xffffffffu);
  };
  std::vector<CellRange> covered(boxes.size());
  // Every (cell, box) it covers, sorted by cell and then box: the cells' members as runs of one flat
  // array, where a hash map of a vector per cell spent most of its time allocating them.
  std::vector<std::pair<std::uint64_t, std::uint32_t>> members;
  members.reserve(2 * boxes.size());
  for (std::uint32_t i = 0; i < boxes.size(); ++i) {
    const PlaneBox& b = boxes[i];
    covered[i] = {cell_of(b.x_low), cell_of(b.y_low), cell_of(b.x_high), cell_of(b.y_high)};
    for (std::int64_t x = covered[i].x0; x <= covered[i].x1; ++x) {
      for (std::int64_t y = covered[i].y0; y <= covered[i].y1; ++y) members.emplace_back(key(x, y), i);
    }
  }
  std::sort(members.begin(), members.end());
  for (std::size_t start = 0, end = 0; start < members.size(); start = end) {
    const std::uint64_t where = members[start].first;
    while (end < members.size() && members[end].first == where) ++end;
    for (std::size_t a = start; a < end; ++a) {
      const CellRange& p = covered[members[a].second];
      for (std::size_t b = a + 1; b < end; ++b) {
        const CellRange& q = covered[members[b].second];
        if (key(std::max(p.x0, q.x0), std::max(p.y0, q.y0)) != where) continue;  // met in another cell
        visit(members[a].second, members[b].second);
      }
    }
  }
}

}  // namespace flatcut
