#include "core/cut/seam_smoothness.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analytic_meshes.h"

namespace flatcut {
namespace {

TEST(SeamSmoothness, AStraightSeamIsOne) {
  std::vector<Vec3> line;
  for (int i = 0; i <= 20; ++i) line.push_back({0.3 * i, -0.1 * i, 2.0});
  EXPECT_NEAR(polyline_smoothness(line), 1.0, 1e-12);
}

TEST(SeamSmoothness, AStaircaseIsTheSquareRootOfTwo) {
  // Steps right, up, right, up... along the diagonal: length 2 per step, the diagonal sqrt(2) per
  // step once smoothed (but near the fixed ends, which keep a little of the stairs).
  std::vector<Vec3> stairs = {{0.0, 0.0, 0.0}};
  for (int step = 0; step < 200; ++step) {
    stairs.push_back({step + 1.0, double(step), 0.0});
    stairs.push_back({step + 1.0, step + 1.0, 0.0});
  }
  EXPECT_NEAR(polyline_smoothness(stairs), std::numbers::sqrt2, 0.01);
  EXPECT_GT(polyline_smoothness(stairs), 1.4);
}

TEST(SeamSmoothness, AFinelyDividedCircleStaysNearOneAndDirectionDoesNotMatter) {
  std::vector<Vec3> circle;
  for (int i = 0; i <= 128; ++i) {
    const double t = 2.0 * std::numbers::pi * (i % 128) / 128.0;
    circle.push_back({std::cos(t), std::sin(t), 0.0});
  }
  // Smoothing shrinks a curve too, each round by about (2 pi / 128)^2 / 4 here: 1.006 in all.
  const double forward = polyline_smoothness(circle);
  EXPECT_GT(forward, 1.0);
  EXPECT_LT(forward, 1.01);
  std::vector<Vec3> backward(circle.rbegin(), circle.rend());
  EXPECT_NEAR(polyline_smoothness(backward), forward, 1e-12);
}

TEST(SeamSmoothness, ShortOrPointLikeSeamsAreOne) {
  EXPECT_EQ(polyline_smoothness(std::vector<Vec3>{{0, 0, 0}, {1, 1, 1}}), 1.0);
  EXPECT_EQ(polyline_smoothness(std::vector<Vec3>{{1, 1, 1}, {1, 1, 1}, {1, 1, 1}}), 1.0);
}

TEST(SeamSmoothness, TheMeanWeighsEachSeamByItsLength) {
  // A flat grid: a straight seam of length 8 along its bottom row and a staircase of 2 x 4 edges.
  const MeshGraph graph = build_mesh_graph(build_mesh(testing::height_field(8, 8.0, [](double, double) { return 0.0; }).polygon_soup()).mesh);
  const auto at = [&](double x, double y) {
    std::uint32_t nearest = 0;
    for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) {
      if (distance(graph.positions[v], Vec3{x, y, 0}) < distance(graph.positions[nearest], Vec3{x, y, 0})) nearest = v;
    }
    return nearest;
  };
  CutGraph cut;
  Seam straight, stairs;
  for (int i = 0; i <= 8; ++i) straight.vertices.push_back(at(i, 0));
  stairs.vertices.push_back(at(0, 1));
  for (int i = 0; i < 4; ++i) {
    stairs.vertices.push_back(at(i + 1, 1 + i));
    stairs.vertices.push_back(at(i + 1, 2 + i));
  }
  cut.seams = {straight, stairs};
  const std::vector<double> smoothness = seam_smoothness(graph, cut);
  ASSERT_EQ(smoothness.size(), 2u);
  EXPECT_NEAR(smoothness[0], 1.0, 1e-12);
  EXPECT_GT(smoothness[1], 1.2);
  EXPECT_NEAR(mean_smoothness(graph, cut, smoothness), (8.0 * 1.0 + 8.0 * smoothness[1]) / 16.0, 1e-12);
}

}  // namespace
}  // namespace flatcut
