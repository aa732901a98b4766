// Pairs of boxes in the plane that may intersect, through a uniform grid: the candidates of the
// pattern's overlap and outline-crossing tests, which would otherwise test every pair.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace flatcut {

struct PlaneBox {
  double x_low, y_low, x_high, y_high;
};

// Calls visit(i, j), i < j, once for every pair of boxes that cover a common cell of a grid of square
// cells of side `cell` (> 0): in the first cell, by rows then columns, that both cover. Boxes of about
// a cell each keep the pairs near the ones that truly intersect. The order of the visits is not part
// of the contract.
template <class Visit>
void for_each_pair_sharing_a_cell(std::span<const PlaneBox> boxes, double cell, Visit&& visit) {
  struct CellRange {
    std::int64_t x0, y0, x1, y1;
  };
  if (boxes.size() < 2) return;
  const auto cell_of = [cell](double x) { return static_cast<std::int64_t>(std::floor(x / cell)); };
  // Calls f(x, y) for each cell of c, by rows then columns.
  const auto for_each_cell = [](const CellRange& c, auto&& f) {
    for (std::int64_t x = c.x0; x <= c.x1; ++x) {
      for (std::int64_t y = c.y0; y <= c.y1; ++y) f(x, y);
    }
  };
  std::vector<CellRange> covered(boxes.size());
  std::size_t memberships = 0;
  CellRange extent{std::numeric_limits<std::int64_t>::max(), std::numeric_limits<std::int64_t>::max(),
                   std::numeric_limits<std::int64_t>::min(), std::numeric_limits<std::int64_t>::min()};
  for (std::uint32_t i = 0; i < boxes.size(); ++i) {
    const PlaneBox& b = boxes[i];
    const CellRange& c = covered[i] = {cell_of(b.x_low), cell_of(b.y_low), cell_of(b.x_high), cell_of(b.y_high)};
    memberships += static_cast<std::size_t>((c.x1 - c.x0 + 1) * (c.y1 - c.y0 + 1));
    extent = {std::min(extent.x0, c.x0), std::min(extent.y0, c.y0), std::max(extent.x1, c.x1), std::max(extent.y1, c.y1)};
  }
  // The boxes of each cell as runs of one flat array, each in increasing box order: by a counting sort
  // over the grid's cells where the grid is no larger than a few times the memberships (a pattern's
  // faces), else by sorting (cell, box) pairs (outline edges spread over a wide layout). A hash map of a
  // vector per cell spent most of its time allocating them; the sort took a tenth of the overlap search.
  struct Run {
    std::int64_t x, y;
    std::size_t begin, end;
  };
  std::vector<std::uint32_t> members(memberships);
  std::vector<Run> runs;
  const auto width = static_cast<std::uint64_t>(extent.x1 - extent.x0) + 1, height = static_cast<std::uint64_t>(extent.y1 - extent.y0) + 1;
  // (Each side bounded first, so that their product cannot overflow.)
  if (width <= 4 * memberships && height <= 4 * memberships && width * height <= 4 * memberships) {
    const auto index = [&](std::int64_t x, std::int64_t y) {
      return static_cast<std::size_t>(static_cast<std::uint64_t>(x - extent.x0) * height + static_cast<std::uint64_t>(y - extent.y0));
    };
    std::vector<std::size_t> start(width * height + 1, 0);
    for (const CellRange& c : covered) for_each_cell(c, [&](std::int64_t x, std::int64_t y) { ++start[index(x, y) + 1]; });
    for (std::size_t k = 1; k < start.size(); ++k) start[k] += start[k - 1];
    std::vector<std::size_t> next(start.begin(), start.end() - 1);
    for (std::uint32_t i = 0; i < covered.size(); ++i) {
      for_each_cell(covered[i], [&](std::int64_t x, std::int64_t y) { members[next[index(x, y)]++] = i; });
    }
    for (std::size_t k = 0; k + 1 < start.size(); ++k) {
      if (start[k + 1] - start[k] < 2) continue;
      runs.push_back({extent.x0 + static_cast<std::int64_t>(k / height), extent.y0 + static_cast<std::int64_t>(k % height), start[k], start[k + 1]});
    }
  } else {
    std::vector<std::pair<std::array<std::int64_t, 2>, std::uint32_t>> keyed;
    keyed.reserve(memberships);
    for (std::uint32_t i = 0; i < covered.size(); ++i) {
      for_each_cell(covered[i], [&](std::int64_t x, std::int64_t y) { keyed.push_back({{x, y}, i}); });
    }
    std::sort(keyed.begin(), keyed.end());
    for (std::size_t begin = 0, end = 0; begin < keyed.size(); begin = end) {
      while (end < keyed.size() && keyed[end].first == keyed[begin].first) ++end;
      if (end - begin >= 2) runs.push_back({keyed[begin].first[0], keyed[begin].first[1], begin, end});
    }
    for (std::size_t k = 0; k < keyed.size(); ++k) members[k] = keyed[k].second;
  }
  for (const Run& run : runs) {
    for (std::size_t a = run.begin; a < run.end; ++a) {
      const CellRange& p = covered[members[a]];
      for (std::size_t b = a + 1; b < run.end; ++b) {
        const CellRange& q = covered[members[b]];
        if (std::max(p.x0, q.x0) != run.x || std::max(p.y0, q.y0) != run.y) continue;  // met in another cell
        visit(members[a], members[b]);
      }
    }
  }
}

}  // namespace flatcut
