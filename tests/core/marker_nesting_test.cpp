// The marker's nesting on a strip: rectangles, whose placed corners show overlaps, gaps and the strip's
// bounds directly; a piece wider than the strip; turns kept to the ones allowed.
#include "core/export/marker_nesting.h"

#include <gtest/gtest.h>

#include <cmath>

namespace flatcut {
namespace {

using Outline = std::vector<std::array<double, 2>>;

Outline rectangle(double width, double height) { return {{0.0, 0.0}, {width, 0.0}, {width, height}, {0.0, height}}; }

// The placed rectangle's box (a quarter or half turn keeps it axis-aligned).
std::array<double, 4> placed_box(const Outline& outline, const NestedPiece& piece) {
  const double turn = piece.rotation * M_PI / 180.0, c = std::cos(turn), s = std::sin(turn);
  std::array<double, 4> box{INFINITY, INFINITY, -INFINITY, -INFINITY};
  for (const auto& q : outline) {
    const double x = c * q[0] - s * q[1] + piece.offset[0], y = s * q[0] + c * q[1] + piece.offset[1];
    box = {std::min(box[0], x), std::min(box[1], y), std::max(box[2], x), std::max(box[3], y)};
  }
  return box;
}

TEST(MarkerNesting, RectanglesLieOnTheStripApartByTheGap) {
  std::vector<Outline> outlines;
  double area = 0.0;
  for (int k = 0; k < 7; ++k) {
    outlines.push_back(rectangle(40.0 + 15.0 * k, 30.0 + 5.0 * (k % 3)));
    area += (40.0 + 15.0 * k) * (30.0 + 5.0 * (k % 3));
  }
  const NestOptions options{.width = 300.0, .gap = 5.0, .rotations = {0.0, 180.0}};
  const Marker marker = nest_on_strip(outlines, options);
  ASSERT_TRUE(marker.nested) << marker.why;
  ASSERT_EQ(marker.pieces.size(), outlines.size());
  EXPECT_GE(marker.length, area / options.width);
  EXPECT_NEAR(marker.utilisation, area / (options.width * marker.length), 1e-12);
  const double slack = 1e-4;  // the integer grid: a ten-millionth of the width, and rounding of turns
  std::vector<std::array<double, 4>> boxes;
  for (std::size_t k = 0; k < outlines.size(); ++k) {
    const double turn = marker.pieces[k].rotation;
    EXPECT_TRUE(std::abs(turn) < 1e-9 || std::abs(turn - 180.0) < 1e-9) << turn;
    const auto box = placed_box(outlines[k], marker.pieces[k]);
    EXPECT_NEAR(box[2] - box[0], 40.0 + 15.0 * static_cast<double>(k), slack);  // a rigid move
    EXPECT_GE(box[0], -slack);
    EXPECT_GE(box[1], -slack);
    EXPECT_LE(box[2], options.width + slack);
    EXPECT_LE(box[3], marker.length + slack);
    boxes.push_back(box);
  }
  for (std::size_t a = 0; a < boxes.size(); ++a) {
    for (std::size_t b = a + 1; b < boxes.size(); ++b) {
      const double apart = std::max({boxes[b][0] - boxes[a][2], boxes[a][0] - boxes[b][2], boxes[b][1] - boxes[a][3], boxes[a][1] - boxes[b][3]});
      EXPECT_GE(apart, options.gap - slack) << "rectangles " << a << " and " << b;
    }
  }
}

TEST(MarkerNesting, APieceWiderThanTheStripIsNotNested) {
  const Marker marker = nest_on_strip({rectangle(50.0, 20.0), rectangle(400.0, 350.0)}, {.width = 300.0, .gap = 5.0});
  EXPECT_FALSE(marker.nested);
  EXPECT_NE(marker.why.find("wide"), std::string::npos) << marker.why;
  // A quarter turn lets a long, narrow piece lie along the strip.
  const Marker turned = nest_on_strip({rectangle(400.0, 100.0)}, {.width = 300.0, .gap = 5.0, .rotations = {0.0, 90.0, 180.0, 270.0}});
  ASSERT_TRUE(turned.nested) << turned.why;
  EXPECT_NEAR(std::fmod(turned.pieces[0].rotation, 180.0), 90.0, 1e-9);
  EXPECT_NEAR(turned.length, 400.0, 1e-3);
}

}  // namespace
}  // namespace flatcut
