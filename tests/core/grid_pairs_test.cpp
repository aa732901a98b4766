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

TEST(GridPairs, VisitsEveryIntersectingPairOnceAndOnlyNearbyOnes) {
  // Boxes of 0.1 to 3 cells, some of them on negative coordinates, against every pair tested.
  std::mt19937 random(7);
  std::uniform_real_distribution<double> where(-20.0, 20.0), size(0.1, 3.0);
  std::vector<PlaneBox> boxes;
  for (int i = 0; i < 400; ++i) {
    const double x = where(random), y = where(random);
    boxes.push_back({x, y, x + size(random), y + size(random)});
  }
  boxes.push_back(boxes[3]);  // a box equal to another
  const double cell = 1.0;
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
  EXPECT_GT(intersecting, 100u);  // the test exercises many pairs
  EXPECT_LT(visits.size(), 4 * intersecting);
}

TEST(GridPairs, NoBoxesNoPairs) {
  int visited = 0;
  for_each_pair_sharing_a_cell(std::span<const PlaneBox>{}, 1.0, [&](std::uint32_t, std::uint32_t) { ++visited; });
  EXPECT_EQ(visited, 0);
}

}  // namespace
}  // namespace flatcut
