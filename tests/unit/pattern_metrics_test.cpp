// Outline crossings: a flat strip laid out straight has none; laid along a spiral of one and a half
// turns, every triangle keeps its orientation but the strip's ends lie over its middle.
#include "core/algorithms/pattern_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analytic_meshes.h"
#include "core/pipeline/cut_pipeline.h"

namespace flatcut {
namespace {

constexpr double pi = 3.14159265358979323846;

class OutlineCrossings : public ::testing::Test {
 protected:
  OutlineCrossings() : job(run_cut_job(testing::strip(240, 3 * pi, 0.2).polygon_soup())) {
    for (std::uint32_t v : job.opened.source_vertex) positions.push_back(job.graph.positions[v]);
  }

  PatternMetrics measure(const std::function<Vec2(double, double)>& layout) const {
    std::vector<Vec2> uv;
    for (const Vec3& p : positions) uv.push_back(layout(p[0], p[1]));
    return measure_pattern(job.graph, job.cut, job.opened, positions, uv);
  }

  CutJobResult job;
  std::vector<Vec3> positions;
};

TEST_F(OutlineCrossings, NoneWhereThePieceLiesFlat) {
  ASSERT_EQ(job.opened.pieces.size(), 1u);
  const PatternMetrics straight = measure([](double s, double t) { return Vec2{s, t}; });
  EXPECT_EQ(straight.flipped_triangles, 0u);
  EXPECT_EQ(straight.outline_crossings, 0u);
  // Bent into a half ring: still no overlap. (The strip's width runs inwards, which keeps the
  // triangles counter-clockwise.)
  const PatternMetrics bent = measure([](double s, double t) {
    const double angle = s / 3, radius = 1.2 - t;
    return Vec2{radius * std::cos(angle), radius * std::sin(angle)};
  });
  EXPECT_EQ(bent.flipped_triangles, 0u);
  EXPECT_EQ(bent.outline_crossings, 0u);
}

TEST_F(OutlineCrossings, CountedWhereThePieceOverlapsItselfWithoutAFlip) {
  // Angle s, radius growing by 0.1 a turn: the strip (0.2 wide) runs over itself for half a turn.
  const PatternMetrics spiral = measure([](double s, double t) {
    const double radius = 1.2 - t + 0.1 * s / (2 * pi);
    return Vec2{radius * std::cos(s), radius * std::sin(s)};
  });
  EXPECT_EQ(spiral.flipped_triangles, 0u);
  // The start's end edge (radius 1 to 1.2) crosses the inner rim of the second turn (radius 1.1 at
  // angle 2 pi), and the finish's end edge (1.15 to 1.35 at 3 pi) the outer rim of the first turn
  // (1.25 at pi): one crossing each, nothing else meets.
  EXPECT_EQ(spiral.outline_crossings, 2u);
}

}  // namespace
}  // namespace flatcut
