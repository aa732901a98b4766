// Outline crossings and overlap share: a flat strip laid out straight has none; laid along a spiral of
// one and a half turns, every triangle keeps its orientation but the strip's ends lie over its middle.
#include "core/pattern/pattern_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analytic_meshes.h"
#include "core/pattern/pattern_overlaps.h"
#include "core/pipeline/cut_pipeline.h"

namespace flatcut {
namespace {

constexpr double pi = 3.14159265358979323846;

class OutlineCrossings : public ::testing::Test {
 protected:
  OutlineCrossings() : job(run_cut_job(testing::strip(240, 3 * pi, 0.2).polygon_soup())) {
    for (std::uint32_t v : job.opened.source_vertex) positions.push_back(job.graph.positions[v]);
  }

  std::vector<Vec2> laid_out(const std::function<Vec2(double, double)>& layout) const {
    std::vector<Vec2> uv;
    for (const Vec3& p : positions) uv.push_back(layout(p[0], p[1]));
    return uv;
  }

  PatternMetrics measure(const std::function<Vec2(double, double)>& layout) const {
    return measure_pattern(job.graph, job.cut, job.opened, positions, laid_out(layout));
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
  EXPECT_EQ(straight.overlap_share, 0.0);
  EXPECT_EQ(bent.overlap_share, 0.0);
}

TEST_F(OutlineCrossings, CountedWhereThePieceOverlapsItselfWithoutAFlip) {
  const PatternMetrics spiral = measure(testing::on_spiral);
  EXPECT_EQ(spiral.flipped_triangles, 0u);
  // The start's end edge (radius 1 to 1.2) crosses the inner rim of the second turn (radius 1.1 at
  // angle 2 pi), and the finish's end edge (1.15 to 1.35 at 3 pi) the outer rim of the first turn
  // (1.25 at pi): one crossing each, nothing else meets.
  EXPECT_EQ(spiral.outline_crossings, 2u);
  // The first half turn (radii 1 to 1.2, growing by 0.05) lies under the last one (1.1 to 1.3): a band
  // 0.1 wide, the integral of 0.1 (1.15 + 0.1 s / 2 pi) over s in [0, pi], 0.36913, of the strip's
  // 0.2 (1.1 + 0.1 s / 2 pi) over [0, 3 pi], 2.21478: a share of exactly 1/6 (the chords of 240
  // segments move it by far less than the tolerance).
  EXPECT_NEAR(spiral.overlap_share, 1.0 / 6.0, 0.002);
}

// overlap_share_of() searches only where flips or crossing outlines leave room for an overlap: where
// it does not, the whole search finds none either; where it does, it is the search's figure.
TEST_F(OutlineCrossings, OverlapShareSkipsTheSearchOnlyWhereItWouldFindNothing) {
  const auto bent = laid_out([](double s, double t) {
    const double angle = s / 2, radius = 1.2 - t;
    return Vec2{radius * std::cos(angle), radius * std::sin(angle)};
  });
  const PatternMetrics bent_metrics = measure_pattern(job.graph, job.cut, job.opened, positions, bent, false);
  ASSERT_EQ(bent_metrics.flipped_triangles + bent_metrics.outline_crossings, 0u);
  EXPECT_EQ(overlap_share(job.opened, bent), 0.0);
  EXPECT_EQ(overlap_share_of(bent_metrics, job.opened, bent), 0.0);

  const auto spiral = laid_out(testing::on_spiral);
  const PatternMetrics spiral_metrics = measure_pattern(job.graph, job.cut, job.opened, positions, spiral, false);
  ASSERT_GT(spiral_metrics.outline_crossings, 0u);
  EXPECT_GT(overlap_share(job.opened, spiral), 0.1);
  EXPECT_EQ(overlap_share_of(spiral_metrics, job.opened, spiral), overlap_share(job.opened, spiral));
}

}  // namespace
}  // namespace flatcut
