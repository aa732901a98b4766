// Notches on a seam's two sides, on an open cylinder: developable, so it flattens to a rectangle whose
// one seam runs up both short sides at the cylinder's height.
#include "core/pattern/seam_notches.h"

#include <gtest/gtest.h>

#include <cmath>

#include "analytic_meshes.h"
#include "core/pipeline/flatten_pipeline.h"

namespace flatcut {
namespace {

double distance2(const Vec2& a, const Vec2& b) { return std::hypot(a[0] - b[0], a[1] - b[1]); }

class SeamNotchesOnACylinder : public ::testing::Test {
 protected:
  void SetUp() override { result = run_flatten_job(testing::open_cylinder(8, 48, 0.5, 1.0).polygon_soup()); }
  std::vector<SeamNotches> notches(double spacing) const {
    return seam_notches(result.cut.graph, result.cut.cut, result.cut.opened, result.flattening.uv, spacing);
  }
  FlattenJobResult result;
};

// Both sides get the start, every 0.3 along, and their end; the n-th notches of the two sides lie the
// same arc length up their sides, and each side's notches run along it 0.3 apart.
TEST_F(SeamNotchesOnACylinder, BothSidesGetTheirNotchesAtTheSameArcLengths) {
  ASSERT_EQ(result.cut.cut.seams.size(), 1u);
  const std::vector<SeamNotches> seams = notches(0.3);
  ASSERT_EQ(seams.size(), 1u);
  for (const SideNotches* side : {&seams[0].left, &seams[0].right}) {
    ASSERT_EQ(side->arc_lengths.size(), 5u);
    for (std::size_t i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(side->arc_lengths[i], 0.3 * static_cast<double>(i));
    EXPECT_NEAR(side->arc_lengths[4], 1.0, 1e-3);  // the side's own length: the cylinder's height
    for (std::size_t i = 1; i < 4; ++i) EXPECT_NEAR(distance2(side->points[i], side->points[i - 1]), 0.3, 1e-3);
    for (const Vec2& n : side->outward) EXPECT_NEAR(std::hypot(n[0], n[1]), 1.0, 1e-12);
  }
  // The two sides are the rectangle's two ends, the circumference apart.
  EXPECT_NEAR(distance2(seams[0].left.points[0], seams[0].right.points[0]), M_PI, 0.05);
  // Their outward normals point away from each other, out of the rectangle.
  const Vec2 across{seams[0].right.points[0][0] - seams[0].left.points[0][0], seams[0].right.points[0][1] - seams[0].left.points[0][1]};
  EXPECT_LT(seams[0].left.outward[2][0] * across[0] + seams[0].left.outward[2][1] * across[1], 0.0);
  EXPECT_GT(seams[0].right.outward[2][0] * across[0] + seams[0].right.outward[2][1] * across[1], 0.0);
}

TEST_F(SeamNotchesOnACylinder, NoSpacingMarksTheEndsOnly) {
  const std::vector<SeamNotches> seams = notches(0.0);
  ASSERT_EQ(seams.size(), 1u);
  EXPECT_EQ(seams[0].left.arc_lengths.size(), 2u);
  EXPECT_EQ(seams[0].right.arc_lengths.size(), 2u);
}

// A spacing far below the seam's length is widened so that a side holds at most max_notches_per_side.
TEST_F(SeamNotchesOnACylinder, ATinySpacingIsWidenedToTheNotchLimit) {
  const std::vector<SeamNotches> seams = notches(1e-12);
  EXPECT_LE(seams[0].left.arc_lengths.size(), static_cast<std::size_t>(max_notches_per_side) + 1);
  EXPECT_GE(seams[0].left.arc_lengths.size(), static_cast<std::size_t>(max_notches_per_side) - 1);
}

}  // namespace
}  // namespace flatcut
