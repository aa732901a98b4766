#include "core/pattern/grid_pairs.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <utility>

namespace flatcut {
namespace {

bool intersect(const PlaneBox& a, const PlaneBox& b) {
  return a.x_low <= b.x_high && b.x_low <= a.x_high && a.y_low <= b.y_high && b.y_low <= a.y_high;
}

// Against every pair tested: each intersecting pair visited once, i < j, and only pairs that share a
// cell. Returns how many pairs intersect.
std::size_t expect_exact_candidates(const std::vector<PlaneBox>& boxes, double cell) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> visits;
  for_each_pair_sharing_a_cell(boxes, cell, [&](std::uint32_t i, std::uint32_t j) {
    EXPECT_LT(i, j);
    ++visits[{i, j}];
  });
  std::size_t intersecting = 0;
  for (std::uint32_t i = 0; i < boxes.size(); ++i) {
    for (std::uint32_t j = i + 1; j < boxes.size(); ++j) {
      if (!intersect(boxes[i], boxes[j])) continue;
      ++intersecting;
      EXPECT_EQ(visits.count({i, j}), 1u) << "boxes " << i << " and " << j << " intersect but were not visited";
    }
  }
  for (const auto& [pair, count] : visits) {
    EXPECT_EQ(count, 1) << "pair " << pair.first << ", " << pair.second;
    // A visited pair shares a cell: its boxes, grown by a cell, intersect.
    const PlaneBox& a = boxes[pair.first];
    const PlaneBox grown{a.x_low - cell, a.y_low - cell, a.x_high + cell, a.y_high + cell};
    EXPECT_TRUE(intersect(grown, boxes[pair.second])) << "pair " << pair.first << ", " << pair.second;
  }
  EXPECT_LT(visits.size(), 4 * intersecting);
  return intersecting;
}

// Boxes of 0.1 to 3 cells within `spread` cells of (x, y).
void add_boxes(std::vector<PlaneBox>& boxes, std::mt19937& random, int count, double x, double y, double spread) {
  std::uniform_real_distribution<double> where(-spread, spread), size(0.1, 3.0);
  for (int i = 0; i < count; ++i) {
    const double bx = x + where(random), by = y + where(random);
    boxes.push_back({bx, by, bx + size(random), by + size(random)});
  }
}

// A dense layout (the grid about as large as the boxes' cells: counted into cells), some boxes on
// negative coordinates.
TEST(GridPairs, VisitsEveryIntersectingPairOnceAndOnlyNearbyOnes) {
  std::mt19937 random(7);
  std::vector<PlaneBox> boxes;
  add_boxes(boxes, random, 400, 0.0, 0.0, 20.0);
  boxes.push_back(boxes[3]);  // a box equal to another
  EXPECT_GT(expect_exact_candidates(boxes, 1.0), 100u);  // the test exercises many pairs
}

// Two clusters a million cells apart: a grid far larger than the boxes' cells, sorted instead.
TEST(GridPairs, SparseLayoutsGiveTheSamePairs) {
  std::mt19937 random(11);
  std::vector<PlaneBox> boxes;
  add_boxes(boxes, random, 200, 0.0, 0.0, 10.0);
  add_boxes(boxes, random, 200, 1e6, -1e6, 10.0);
  boxes.push_back(boxes[250]);
  EXPECT_GT(expect_exact_candidates(boxes, 1.0), 100u);
}

TEST(GridPairs, NoBoxesNoPairs) {
  int visited = 0;
  for_each_pair_sharing_a_cell(std::span<const PlaneBox>{}, 1.0, [&](std::uint32_t, std::uint32_t) { ++visited; });
  EXPECT_EQ(visited, 0);
}

}  // namespace
}  // namespace flatcut
