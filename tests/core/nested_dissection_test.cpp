#include "core/numerics/nested_dissection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>
#include <vector>

namespace flatcut {
namespace {

// A graph's lower triangle by columns, as SymmetricPattern views it.
struct LowerPattern {
  std::vector<int> column_start, rows;
  SymmetricPattern view() const { return {column_start, rows}; }
};

LowerPattern lower_pattern(std::size_t n, std::vector<std::pair<int, int>> edges) {
  for (auto& [a, b] : edges) {
    if (a > b) std::swap(a, b);
  }
  std::sort(edges.begin(), edges.end());
  LowerPattern pattern;
  pattern.column_start.assign(n + 1, 0);
  for (const auto& [col, row] : edges) ++pattern.column_start[static_cast<std::size_t>(col) + 1];
  std::partial_sum(pattern.column_start.begin(), pattern.column_start.end(), pattern.column_start.begin());
  for (const auto& edge : edges) pattern.rows.push_back(edge.second);
  return pattern;
}

// A k x k grid with both diagonals of every cell (the stencil of the spring systems, which join the
// two far corners of each edge's triangles), row by row.
std::vector<std::pair<int, int>> grid_edges(int k, int offset = 0) {
  std::vector<std::pair<int, int>> edges;
  auto id = [&](int x, int y) { return offset + y * k + x; };
  for (int y = 0; y < k; ++y) {
    for (int x = 0; x < k; ++x) {
      if (x + 1 < k) edges.emplace_back(id(x, y), id(x + 1, y));
      if (y + 1 < k) edges.emplace_back(id(x, y), id(x, y + 1));
      if (x + 1 < k && y + 1 < k) edges.emplace_back(id(x, y), id(x + 1, y + 1)), edges.emplace_back(id(x + 1, y), id(x, y + 1));
    }
  }
  return edges;
}

// Entries of the Cholesky factor below the diagonal when vertices are eliminated in `order` (the
// graph of the remaining vertices gains a clique on each eliminated vertex's neighbours).
std::size_t fill_of(std::size_t n, const std::vector<std::pair<int, int>>& edges, const std::vector<int>& order) {
  std::vector<int> position(n);
  for (std::size_t k = 0; k < n; ++k) position[static_cast<std::size_t>(order[k])] = static_cast<int>(k);
  std::vector<std::set<int>> later(n);  // by position: the later neighbours
  for (auto [a, b] : edges) {
    const int pa = position[static_cast<std::size_t>(a)], pb = position[static_cast<std::size_t>(b)];
    later[static_cast<std::size_t>(std::min(pa, pb))].insert(std::max(pa, pb));
  }
  std::size_t entries = 0;
  for (std::size_t k = 0; k < n; ++k) {
    entries += later[k].size();
    if (later[k].empty()) continue;
    // The column's structure passes to its first later row (the elimination tree's parent).
    const int parent = *later[k].begin();
    for (int row : later[k]) {
      if (row != parent) later[static_cast<std::size_t>(parent)].insert(row);
    }
  }
  return entries;
}

// Vertices by part, ties by index: the nested-dissection order without CAMD.
std::vector<int> order_by_part(const std::vector<int>& parts) {
  std::vector<int> order(parts.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return parts[static_cast<std::size_t>(a)] < parts[static_cast<std::size_t>(b)]; });
  return order;
}

// The number of connected pieces that the vertices with keep(v) form.
template <typename Keep>
int pieces_of(std::size_t n, const std::vector<std::pair<int, int>>& edges, Keep keep) {
  std::vector<std::vector<int>> neighbours(n);
  for (auto [a, b] : edges) neighbours[static_cast<std::size_t>(a)].push_back(b), neighbours[static_cast<std::size_t>(b)].push_back(a);
  std::vector<bool> seen(n, false);
  int pieces = 0;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (!keep(static_cast<int>(seed)) || seen[seed]) continue;
    ++pieces;
    std::vector<int> stack{static_cast<int>(seed)};
    seen[seed] = true;
    while (!stack.empty()) {
      const int v = stack.back();
      stack.pop_back();
      for (int w : neighbours[static_cast<std::size_t>(v)]) {
        if (keep(w) && !seen[static_cast<std::size_t>(w)]) seen[static_cast<std::size_t>(w)] = true, stack.push_back(w);
      }
    }
  }
  return pieces;
}

TEST(NestedDissection, CutsAGridsFillFarBelowItsBand) {
  const int k = 96;
  const std::size_t n = static_cast<std::size_t>(k * k);
  const auto edges = grid_edges(k);
  const std::vector<int> parts = nested_dissection_parts(lower_pattern(n, edges).view(), 16);
  std::vector<int> natural(n);
  std::iota(natural.begin(), natural.end(), 0);
  // Row by row, the band holds about k + 1 entries per column; a nested dissection O(n log n) in all,
  // even with each part's vertices in index order (CAMD orders them in the solver).
  const std::size_t banded = fill_of(n, edges, natural), dissected = fill_of(n, edges, order_by_part(parts));
  EXPECT_GT(banded, static_cast<std::size_t>(k - 1) * n);
  EXPECT_LT(dissected, banded / 2);
}

TEST(NestedDissection, LeavesComeBeforeTheSeparatorsAroundThem) {
  const int k = 40;
  const std::size_t leaf_size = 30;
  const std::size_t n = static_cast<std::size_t>(k * k);
  const auto edges = grid_edges(k);
  const std::vector<int> parts = nested_dissection_parts(lower_pattern(n, edges).view(), static_cast<int>(leaf_size));
  ASSERT_EQ(parts.size(), n);
  const auto count = static_cast<std::size_t>(*std::max_element(parts.begin(), parts.end()) + 1);
  std::vector<std::size_t> size(count, 0);
  for (int p : parts) ++size[static_cast<std::size_t>(p)];
  for (std::size_t s : size) EXPECT_GT(s, 0u);  // numbered without gaps
  // A part with no neighbour in an earlier part is a leaf: a connected piece of at most leaf_size
  // vertices, all of whose neighbours are in separators eliminated after it.
  std::vector<bool> has_earlier_neighbour(count, false);
  for (auto [a, b] : edges) {
    const int pa = parts[static_cast<std::size_t>(a)], pb = parts[static_cast<std::size_t>(b)];
    if (pa != pb) has_earlier_neighbour[static_cast<std::size_t>(std::max(pa, pb))] = true;
  }
  int leaves = 0;
  for (std::size_t p = 0; p < count; ++p) {
    if (has_earlier_neighbour[p]) continue;
    ++leaves;
    EXPECT_LE(size[p], leaf_size);
    EXPECT_EQ(pieces_of(n, edges, [&](int v) { return parts[static_cast<std::size_t>(v)] == static_cast<int>(p); }), 1);
  }
  EXPECT_GE(leaves, static_cast<int>(n / leaf_size) / 2);
  // The last part is the top separator: without it the grid falls apart.
  const int top = static_cast<int>(count) - 1;
  EXPECT_GE(pieces_of(n, edges, [&](int v) { return parts[static_cast<std::size_t>(v)] != top; }), 2);
}

TEST(NestedDissection, PiecesOfADisconnectedGraphAreDissectedApart) {
  const int k = 30;
  auto edges = grid_edges(k);
  const auto second = grid_edges(k, k * k);
  edges.insert(edges.end(), second.begin(), second.end());
  const std::size_t n = static_cast<std::size_t>(2 * k * k + 1);  // and one vertex with no edge
  const std::vector<int> parts = nested_dissection_parts(lower_pattern(n, edges).view(), 16);
  ASSERT_EQ(parts.size(), n);
  std::set<int> first_parts(parts.begin(), parts.begin() + k * k), second_parts(parts.begin() + k * k, parts.end() - 1);
  for (int p : first_parts) EXPECT_EQ(second_parts.count(p), 0u);  // no part spans both grids
  EXPECT_EQ(std::count(parts.begin(), parts.end(), parts.back()), 1);
}

TEST(NestedDissection, ReadsTheLowerTriangleOfAWholeMatrix) {
  const int k = 20;
  const std::size_t n = static_cast<std::size_t>(k * k);
  const auto edges = grid_edges(k);
  const LowerPattern lower = lower_pattern(n, edges);
  // The same graph given by both triangles and the diagonal.
  std::vector<std::pair<int, int>> both = edges;
  for (auto [a, b] : edges) both.emplace_back(b, a);
  LowerPattern full;
  full.column_start.assign(n + 1, 0);
  std::vector<std::vector<int>> columns(n);
  for (auto [a, b] : both) columns[static_cast<std::size_t>(a)].push_back(b);
  for (std::size_t j = 0; j < n; ++j) {
    columns[j].push_back(static_cast<int>(j));
    std::sort(columns[j].begin(), columns[j].end());
    full.rows.insert(full.rows.end(), columns[j].begin(), columns[j].end());
    full.column_start[j + 1] = static_cast<int>(full.rows.size());
  }
  EXPECT_EQ(nested_dissection_parts(lower.view(), 16), nested_dissection_parts(full.view(), 16));
}

TEST(NestedDissection, AnEmptyGraphHasNoParts) {
  const std::vector<int> start{0};
  EXPECT_TRUE(nested_dissection_parts({start, {}}).empty());
}

}  // namespace
}  // namespace flatcut
