// Splitting a piece that overlaps itself: a flat strip laid along a spiral of one and a half turns
// (every triangle counter-clockwise) has its ends over its middle; the shortest split is one edge
// across the strip, after which neither half overlaps itself in the same layout.
#include "core/cut/overlap_split.h"
#include "core/pattern/pattern_overlaps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "analytic_meshes.h"
#include "core/pipeline/cut_pipeline.h"

namespace flatcut {
namespace {

constexpr double pi = 3.14159265358979323846;
constexpr double width = 0.2;

class OverlapSplit : public ::testing::Test {
 protected:
  OverlapSplit() : job(run_cut_job(testing::strip(240, 3 * pi, width).polygon_soup())) {}

  std::vector<Vec2> layout(const OpenedMesh& opened, const std::function<Vec2(double, double)>& place) const {
    std::vector<Vec2> uv;
    for (std::uint32_t v : opened.source_vertex) uv.push_back(place(job.graph.positions[v][0], job.graph.positions[v][1]));
    return uv;
  }

  CutJobResult job;
};

TEST_F(OverlapSplit, SplitsAcrossTheStripByOneEdge) {
  CutGraph cut = job.cut;
  const std::size_t seams_before = cut.seams.size();
  ASSERT_EQ(add_overlap_cuts(job.graph, job.opened, layout(job.opened, testing::on_spiral), cut, 8), 1u);
  ASSERT_EQ(cut.seams.size(), seams_before + 1);
  const Seam& seam = cut.seams.back();
  EXPECT_EQ(seam.reason, SeamReason::overlap);
  ASSERT_EQ(seam.vertices.size(), 2u);  // one edge across the strip, the shortest split
  const Vec3& a = job.graph.positions[seam.vertices[0]];
  const Vec3& b = job.graph.positions[seam.vertices[1]];
  EXPECT_NEAR(distance(a, b), width, 1e-12);
  // Between the overlapping ends, so that neither half overlaps itself.
  EXPECT_GT(a[0], pi - 0.1);
  EXPECT_LT(a[0], 2 * pi + 0.1);
  const OpenedMesh split = open_along_seams(job.graph, cut.seam_edge);
  ASSERT_EQ(split.pieces.size(), 2u);
  for (const auto& piece : split.pieces) {
    EXPECT_EQ(piece.euler_characteristic, 1);
    EXPECT_EQ(piece.boundary_loops, 1u);
  }
  const auto overlapping = overlapping_faces(split, layout(split, testing::on_spiral));
  EXPECT_EQ(std::count(overlapping.begin(), overlapping.end(), true), 0);
}

// The strip is 3 pi long and its split falls between pi and 2 pi: a part must keep a third of its
// area at least, so a limit of two fifths of the strip's area refuses the split.
TEST_F(OverlapSplit, LeavesNoPartUnderTheLeastArea) {
  const double area = 3 * pi * width;
  CutGraph cut = job.cut;
  EXPECT_EQ(add_overlap_cuts(job.graph, job.opened, layout(job.opened, testing::on_spiral), cut, 8, 0.4 * area), 0u);
  EXPECT_EQ(cut.seams.size(), job.cut.seams.size());
  EXPECT_EQ(add_overlap_cuts(job.graph, job.opened, layout(job.opened, testing::on_spiral), cut, 8, 0.2 * area), 1u);
}

TEST_F(OverlapSplit, LeavesAPieceThatLiesFlat) {
  CutGraph cut = job.cut;
  EXPECT_EQ(add_overlap_cuts(job.graph, job.opened, layout(job.opened, [](double s, double t) { return Vec2{s, t}; }), cut, 8), 0u);
  EXPECT_EQ(cut.seams.size(), job.cut.seams.size());
  // Nor does it split anything with no budget.
  EXPECT_EQ(add_overlap_cuts(job.graph, job.opened, layout(job.opened, testing::on_spiral), cut, 0), 0u);
}

}  // namespace
}  // namespace flatcut
