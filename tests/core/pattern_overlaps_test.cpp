// Faces of a pattern that overlap others of their piece, and the area they share: two triangles whose
// intersection is known, touching faces that do not overlap, and the strip laid along a spiral, whose
// ends lie over its middle.
#include "core/pattern/pattern_overlaps.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>

#include "analytic_meshes.h"
#include "core/pipeline/cut_pipeline.h"

namespace flatcut {
namespace {

constexpr double pi = 3.14159265358979323846;

// Two triangles of one piece, corners 0-2 and 3-5 (only the faces and pieces matter here).
OpenedMesh two_triangles() {
  OpenedMesh opened;
  opened.faces = {{0, 1, 2}, {3, 4, 5}};
  opened.piece = {0, 0};
  return opened;
}

TEST(PatternOverlaps, SharedAreaOfTwoTriangles) {
  const OpenedMesh opened = two_triangles();
  // x + y <= 2 in the positive quadrant, and the same moved 1 along x: they share the triangle
  // (1, 0), (2, 0), (1, 1), of area 1/2.
  const std::vector<Vec2> uv = {{0, 0}, {2, 0}, {0, 2}, {1, 0}, {3, 0}, {1, 2}};
  const auto pairs = overlapping_face_pairs(opened, uv);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0], std::make_pair(0u, 1u));
  EXPECT_NEAR(shared_area(opened, uv, pairs), 0.5, 1e-15);
  // In different pieces they do not count: a piece overlapping another is the layout's business.
  OpenedMesh apart = opened;
  apart.piece = {0, 1};
  EXPECT_TRUE(overlapping_face_pairs(apart, uv).empty());
}

// Found by tests/check/check_pattern.py: a flipped (clockwise) face hid its overlaps.
TEST(PatternOverlaps, AFlippedFaceOverlapsAsItsGroundDoes) {
  OpenedMesh opened = two_triangles();
  const std::vector<Vec2> uv = {{0, 0}, {2, 0}, {0, 2}, {1, 0}, {3, 0}, {1, 2}};
  for (const auto& order : {std::array<std::uint32_t, 3>{3, 5, 4}, std::array<std::uint32_t, 3>{4, 3, 5}}) {
    opened.faces[1] = order;  // clockwise in the pattern
    for (const bool flip_first : {false, true}) {
      opened.faces[0] = flip_first ? std::array<std::uint32_t, 3>{0, 2, 1} : std::array<std::uint32_t, 3>{0, 1, 2};
      const auto pairs = overlapping_face_pairs(opened, uv);
      ASSERT_EQ(pairs.size(), 1u);
      EXPECT_NEAR(shared_area(opened, uv, pairs), 0.5, 1e-15);
    }
  }
}

TEST(PatternOverlaps, TouchingIsNotOverlapping) {
  const OpenedMesh opened = two_triangles();
  // Along one edge, as the two sides of a seam that has not opened, and at one corner.
  const std::vector<Vec2> along = {{0, 0}, {1, 0}, {0, 1}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_TRUE(overlapping_face_pairs(opened, along).empty());
  const std::vector<Vec2> corner = {{0, 0}, {1, 0}, {0, 1}, {1, 0}, {2, 0}, {1, 1}};
  EXPECT_TRUE(overlapping_face_pairs(opened, corner).empty());
}

TEST(PatternOverlaps, FindsTheSpiralStripsEnds) {
  const CutJobResult job = run_cut_job(testing::strip(240, 3 * pi, 0.2).polygon_soup());
  const auto layout = [&](const std::function<Vec2(double, double)>& place) {
    std::vector<Vec2> uv;
    for (std::uint32_t v : job.opened.source_vertex) uv.push_back(place(job.graph.positions[v][0], job.graph.positions[v][1]));
    return uv;
  };
  const auto straight = overlapping_faces(job.opened, layout([](double s, double t) { return Vec2{s, t}; }));
  EXPECT_EQ(std::count(straight.begin(), straight.end(), true), 0);
  const auto spiral = overlapping_faces(job.opened, layout(testing::on_spiral));
  // Overlapping faces lie in the first half turn and in the last one, and nowhere between.
  std::size_t first = 0, last = 0;
  for (std::uint32_t f = 0; f < spiral.size(); ++f) {
    if (!spiral[f]) continue;
    const double s = job.graph.positions[job.graph.faces[f][0]][0];
    EXPECT_TRUE(s < pi + 0.1 || s > 2 * pi - 0.1) << "face " << f << " at s = " << s;
    (s < 1.5 * pi ? first : last) += 1;
  }
  EXPECT_GT(first, 10u);
  EXPECT_GT(last, 10u);
}

}  // namespace
}  // namespace flatcut
