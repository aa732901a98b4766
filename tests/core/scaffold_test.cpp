#include "core/flatten/scaffold.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "planar_fan.h"

namespace flatcut {
namespace {

double area_of(const std::vector<Vec2>& points, const std::array<std::uint32_t, 3>& face) {
  return 0.5 * doubled_signed_area(points[face[0]], points[face[1]], points[face[2]]);
}

double smallest_angle(const std::vector<Vec2>& points, const std::array<std::uint32_t, 3>& face) {
  double least = 4.0;
  for (std::size_t k = 0; k < 3; ++k) {
    const Vec2 &a = points[face[k]], &b = points[face[(k + 1) % 3]], &c = points[face[(k + 2) % 3]];
    const double ux = b[0] - a[0], uy = b[1] - a[1], vx = c[0] - a[0], vy = c[1] - a[1];
    least = std::min(least, std::acos((ux * vx + uy * vy) / (std::hypot(ux, uy) * std::hypot(vx, vy))));
  }
  return least;
}

TEST(Scaffold, FillsTheFrameAroundASquareAndNothingInside) {
  const std::vector<Vec2> uv = {{0, 0}, {1, 0}, {2, 0}, {2, 2}, {0, 2}, {1, 1}};  // 5: inside, not on the outline
  const std::vector<std::uint32_t> outline = {0, 1, 2, 3, 4};
  const std::optional<Scaffold> scaffold = scaffold_around(uv, outline, {1.0, 1.0});
  ASSERT_TRUE(scaffold);
  std::vector<Vec2> all = uv;
  all.insert(all.end(), scaffold->points.begin(), scaffold->points.end());
  // Five frame points a side of a square three times the outline's: (-2, -2) to (4, 4).
  ASSERT_EQ(scaffold->points.size(), scaffold->steiner_points + 20);
  EXPECT_EQ(scaffold->points[scaffold->steiner_points], (Vec2{-2, -2}));
  double area = 0.0;
  for (const auto& face : scaffold->faces) {
    EXPECT_GT(area_of(all, face), 0.0);  // counter-clockwise
    for (std::uint32_t v : face) EXPECT_NE(v, 5u);
    area += area_of(all, face);
  }
  EXPECT_NEAR(area, 36.0 - 4.0, 1e-9);  // the frame's square less the outline's
  // A loop given clockwise has the same scaffold.
  const std::vector<std::uint32_t> clockwise = {4, 3, 2, 1, 0};
  EXPECT_EQ(scaffold_around(uv, clockwise, {1.0, 1.0})->faces.size(), scaffold->faces.size());
}

TEST(Scaffold, AnOutlineThatCrossesOrTouchesItselfHasNone) {
  const std::vector<Vec2> bowtie = {{0, 0}, {2, 2}, {2, 0}, {0, 2}};
  EXPECT_FALSE(scaffold_around(bowtie, std::vector<std::uint32_t>{0, 1, 2, 3}, {1.5, 1.0}));
  const std::vector<Vec2> pinched = {{0, 0}, {1, 0}, {1, 1}, {1, 0}, {2, 0}, {2, 2}};
  EXPECT_FALSE(scaffold_around(pinched, std::vector<std::uint32_t>{0, 1, 2, 3, 4, 5}, {1.5, 1.0}));
  // A fan wrapped one and a half times round, and the same fan opened to a third of a turn.
  const testing::PlanarFan fan(3, 24, 3 * 3.14159265358979, 2.0);
  EXPECT_GT(testing::crossings_of(fan.developed, fan.outline), 0);
  EXPECT_FALSE(scaffold_around(fan.developed, fan.outline, {0.5, 0.2}));
  EXPECT_FALSE(outline_is_simple(fan.developed, fan.outline));
  EXPECT_TRUE(outline_is_simple(fan.start, fan.outline));
}

// Between a fan's long sides and the frame the free space is refined: Steiner points that make the
// triangles away from the outline no thinner than 20 degrees, where an unrefined triangulation would
// join the fan's corners to the frame's with slivers.
TEST(Scaffold, TheFreeSpaceIsRefinedToWellShapedTriangles) {
  const testing::PlanarFan fan(3, 24, 3 * 3.14159265358979, 2.0);
  const std::optional<Scaffold> scaffold = scaffold_around(fan.start, fan.outline, {0.5, 0.2});
  ASSERT_TRUE(scaffold);
  EXPECT_GT(scaffold->steiner_points, 0u);
  std::vector<Vec2> all = fan.start;
  all.insert(all.end(), scaffold->points.begin(), scaffold->points.end());
  std::size_t steiner_faces = 0, well_shaped = 0;
  for (const auto& face : scaffold->faces) {
    EXPECT_GT(area_of(all, face), 0.0);
    const bool all_steiner = std::all_of(face.begin(), face.end(), [&](std::uint32_t v) {
      return v >= fan.start.size() && v < fan.start.size() + scaffold->steiner_points;
    });
    if (!all_steiner) continue;
    ++steiner_faces;
    well_shaped += smallest_angle(all, face) > 20.0 * 3.14159265358979 / 180 ? 1 : 0;
  }
  EXPECT_GT(steiner_faces, 0u);
  EXPECT_EQ(well_shaped, steiner_faces);
}

}  // namespace
}  // namespace flatcut
