// The cut line: a piece's sew loops offset outward by the seam allowance (Clipper), or each edge by a
// width of its own, on shapes whose offset is known exactly.
#include "core/export/seam_allowance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace flatcut {
namespace {

using Loop = std::vector<Vec2>;

double signed_area(const Loop& loop) {
  double twice = 0.0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const Vec2& a = loop[i];
    const Vec2& b = loop[(i + 1) % loop.size()];
    twice += a[0] * b[1] - a[1] * b[0];
  }
  return twice / 2;
}

double total_area(const std::vector<Loop>& loops) {
  double area = 0.0;
  for (const Loop& loop : loops) area += signed_area(loop);
  return area;
}

Loop square(double low, double high) { return {{low, low}, {high, low}, {high, high}, {low, high}}; }

Loop reversed(Loop loop) {
  std::reverse(loop.begin(), loop.end());
  return loop;
}

// A right angle's mitre reaches sqrt(2) allowances out, under the limit of 2: the cut line of a unit
// square is the square grown by the allowance on every side.
TEST(SeamAllowance, ASquaresCutLineIsTheSquareGrownByTheAllowance) {
  const std::vector<Loop> sew{square(0, 1)};
  const std::vector<Loop> cut = cut_line(sew, {.width = 0.1});
  ASSERT_EQ(cut.size(), 1u);
  EXPECT_NEAR(signed_area(cut[0]), 1.2 * 1.2, 1e-7);
  for (const Vec2& p : cut[0]) {
    EXPECT_NEAR(std::max(std::abs(p[0] - 0.5), std::abs(p[1] - 0.5)), 0.6, 1e-7);
  }
}

// A hole runs against its piece; it shrinks by the allowance. The same whichever way the piece lies
// (a mirrored layout runs every loop the other way).
TEST(SeamAllowance, AHoleShrinksByTheAllowanceWhicheverWayThePieceRuns) {
  for (bool mirrored : {false, true}) {
    std::vector<Loop> sew{square(0, 1), reversed(square(0.4, 0.6))};
    if (mirrored) sew = {reversed(sew[0]), reversed(sew[1])};
    const std::vector<Loop> cut = cut_line(sew, {.width = 0.05});
    ASSERT_EQ(cut.size(), 2u) << mirrored;
    EXPECT_NEAR(total_area(cut), 1.1 * 1.1 - 0.1 * 0.1, 1e-7) << mirrored;
    const auto hole = std::find_if(cut.begin(), cut.end(), [](const Loop& l) { return signed_area(l) < 0; });
    ASSERT_NE(hole, cut.end());
    EXPECT_NEAR(signed_area(*hole), -0.01, 1e-8);
  }
}

// A point of 20 degrees would mitre out 5.8 allowances, over the limit of 2: the cut line squares it off
// one allowance from the point, across its bisector.
TEST(SeamAllowance, ASharpPointIsSquaredAtTwiceTheAllowance) {
  const double half_angle = 10.0 * M_PI / 180;
  const Loop sew{{0, 0}, {1, -std::tan(half_angle)}, {1, std::tan(half_angle)}};
  const double width = 0.05;
  const std::vector<Loop> cut = cut_line(std::vector<Loop>{sew}, {.width = width});
  ASSERT_EQ(cut.size(), 1u);
  const double leftmost = std::min_element(cut[0].begin(), cut[0].end(), [](const Vec2& a, const Vec2& b) { return a[0] < b[0]; })->at(0);
  EXPECT_NEAR(leftmost, -width, 1e-7);
  EXPECT_EQ(std::count_if(cut[0].begin(), cut[0].end(), [&](const Vec2& p) { return std::abs(p[0] - leftmost) < 1e-7; }), 2);
  EXPECT_GT(cut[0].size(), 3u);
}

TEST(SeamAllowance, NoAllowanceGivesTheSewArea) {
  const std::vector<Loop> cut = cut_line(std::vector<Loop>{reversed(square(0, 2))}, {.width = 0.0});
  ASSERT_EQ(cut.size(), 1u);
  EXPECT_NEAR(signed_area(cut[0]), 4.0, 1e-7);
}

// An outline that crosses itself is cut around the area it covers.
TEST(SeamAllowance, AnOutlineOverItselfIsCutAroundWhatItCovers) {
  // Two unit squares overlapping in a 0.5 x 1 strip, as one loop would run around a piece folded over.
  const std::vector<Loop> sew{square(0, 1), {{0.5, 0}, {1.5, 0}, {1.5, 1}, {0.5, 1}}};
  const std::vector<Loop> cut = cut_line(sew, {.width = 0.1});
  ASSERT_EQ(cut.size(), 1u);
  EXPECT_NEAR(signed_area(cut[0]), 1.7 * 1.2, 1e-7);
}

// Whether p lies inside the loop (crossings of a ray to the right).
bool encloses(const Loop& loop, const Vec2& p) {
  bool inside = false;
  for (std::size_t i = 0, j = loop.size() - 1; i < loop.size(); j = i++) {
    const Vec2 &a = loop[i], &b = loop[j];
    if ((a[1] > p[1]) != (b[1] > p[1]) && p[0] < a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1])) inside = !inside;
  }
  return inside;
}

// A fold's flipped triangles: where one lies over the piece the outline winds round it once each way,
// so the area it encloses leaves it out; given as covered, the cut line runs round it too, either way
// round, with every width.
TEST(SeamAllowance, TheCutLineAlsoSurroundsTheCoveredTriangles) {
  const std::vector<Loop> sew{square(0, 1)};
  const std::vector<std::array<Vec2, 3>> flipped{{Vec2{1, 0}, Vec2{1, 1}, Vec2{2, 0.5}}};  // clockwise
  EXPECT_FALSE(encloses(cut_line(sew, {.width = 0.1})[0], {1.5, 0.5}));
  const std::vector<std::vector<double>> widths{{0.1, 0.3, 0.1, 0.1}};
  for (const std::vector<Loop>& cut : {cut_line(sew, {.width = 0.1}, flipped), cut_line(sew, widths, 2.0, flipped)}) {
    ASSERT_EQ(cut.size(), 1u);
    EXPECT_TRUE(encloses(cut[0], {1.5, 0.5}));
    EXPECT_TRUE(encloses(cut[0], {1.95, 0.5}));
    EXPECT_TRUE(encloses(cut[0], {2.05, 0.5}));  // within the allowance of the triangle's point
    EXPECT_FALSE(encloses(cut[0], {2.5, 0.5}));
  }
}

// Each edge offset by its own width (a hem wider than the seams): a square whose right side has three
// times the others' width is cut as the rectangle grown by 0.1 on three sides and 0.3 on that one,
// its corners mitred to where the offset sides cross. Either way round.
TEST(SeamAllowance, EachEdgeIsOffsetByItsOwnWidth) {
  for (bool mirrored : {false, true}) {
    std::vector<Loop> sew{square(0, 1)};                      // bottom, right, top, left
    std::vector<std::vector<double>> widths{{0.1, 0.3, 0.1, 0.1}};
    if (mirrored) sew = {{{0, 0}, {0, 1}, {1, 1}, {1, 0}}}, widths = {{0.1, 0.1, 0.3, 0.1}};  // left, top, right, bottom
    const std::vector<Loop> cut = cut_line(sew, widths);
    ASSERT_EQ(cut.size(), 1u) << mirrored;
    EXPECT_NEAR(signed_area(cut[0]), 1.4 * 1.2, 1e-7) << mirrored;
    for (const Vec2& p : cut[0]) {
      const bool on_side = std::abs(p[0] + 0.1) < 1e-7 || std::abs(p[0] - 1.3) < 1e-7 || std::abs(p[1] + 0.1) < 1e-7 ||
                           std::abs(p[1] - 1.1) < 1e-7;
      EXPECT_TRUE(on_side) << p[0] << ", " << p[1];
    }
  }
}

// Where the width changes along a straight run, the cut line steps out; at the corner after it, it
// runs on to where the wide edge's offset meets the next one's.
TEST(SeamAllowance, TheCutLineStepsWhereTheWidthChangesAlongAStraightRun) {
  const std::vector<Loop> sew{{{0, 0}, {0.5, 0}, {1, 0}, {1, 1}, {0, 1}}};
  const std::vector<Loop> cut = cut_line(sew, std::vector<std::vector<double>>{{0.1, 0.3, 0.1, 0.1, 0.1}});
  ASSERT_EQ(cut.size(), 1u);
  EXPECT_NEAR(signed_area(cut[0]), 1.2 * 1.2 + 0.6 * 0.2, 1e-7);
  const double lowest = std::min_element(cut[0].begin(), cut[0].end(), [](const Vec2& a, const Vec2& b) { return a[1] < b[1]; })->at(1);
  EXPECT_NEAR(lowest, -0.3, 1e-7);
}

// Equal widths give the cut line of the one allowance, and all zero the sew area.
TEST(SeamAllowance, EqualWidthsGiveTheOneAllowancesCutLine) {
  const std::vector<Loop> sew{square(0, 1)};
  EXPECT_EQ(cut_line(sew, std::vector<std::vector<double>>{{0.1, 0.1, 0.1, 0.1}}), cut_line(sew, {.width = 0.1}));
  EXPECT_NEAR(signed_area(cut_line(sew, std::vector<std::vector<double>>{{0.0, 0.0, 0.0, 0.0}})[0]), 1.0, 1e-7);
}

}  // namespace
}  // namespace flatcut
