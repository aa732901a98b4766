#include "core/flatten/symmetric_dirichlet.h"

#include <gtest/gtest.h>

#include <cmath>

#include "planar_fan.h"
#include "planar_grid.h"

namespace flatcut {
namespace {

using Grid = testing::PlanarGrid;

TEST(SymmetricDirichlet, SquashedGridRelaxesToAnIsometry) {
  const Grid grid(8);
  std::vector<Vec2> uv = grid.points;
  for (Vec2& p : uv) p = {p[0] * 1.7 + 0.2 * p[1], p[1] * 0.3};  // affine, no flips
  SymmetricDirichletOptions options;
  options.max_iterations = 500;
  options.relative_tolerance = 1e-12;
  const SymmetricDirichletReport report = minimise_symmetric_dirichlet(grid.faces, grid.rest, uv, options);
  // 4 * total rest area (8 x 8 unit squares) is the energy of an isometry, its minimum.
  EXPECT_NEAR(report.final_energy, 4 * 64.0, 1e-6);
  EXPECT_LT(report.final_energy, report.initial_energy);
  for (const auto& f : grid.faces) {
    for (int k = 0; k < 3; ++k) {
      const Vec2 &a = uv[f[static_cast<std::size_t>(k)]], &b = uv[f[static_cast<std::size_t>((k + 1) % 3)]];
      const Vec2 &ra = grid.points[f[static_cast<std::size_t>(k)]], &rb = grid.points[f[static_cast<std::size_t>((k + 1) % 3)]];
      EXPECT_NEAR(std::hypot(a[0] - b[0], a[1] - b[1]), std::hypot(ra[0] - rb[0], ra[1] - rb[1]), 1e-4);
    }
  }
}

TEST(SymmetricDirichlet, CrowdedStartNeverFlipsAndTheEnergyFalls) {
  const Grid grid(12);
  // Interior vertices pulled almost onto the centre, as in Tutte's embedding of a deep piece: every
  // triangle keeps a positive but tiny area.
  std::vector<Vec2> uv = grid.points;
  for (Vec2& p : uv) {
    const double dx = p[0] - 6, dy = p[1] - 6, r = std::max(std::abs(dx), std::abs(dy));
    const double scale = r == 6 ? 1.0 : 1e-3 + r / 6 * r / 6 * r / 6;
    p = {6 + dx * scale, 6 + dy * scale};
  }
  ASSERT_GT(grid.min_signed_area(uv), 0.0);
  const SymmetricDirichletReport report = minimise_symmetric_dirichlet(grid.faces, grid.rest, uv);
  EXPECT_GT(grid.min_signed_area(uv), 0.0);
  EXPECT_GT(report.initial_energy, 100 * 4 * 144.0);
  EXPECT_LT(report.final_energy, 1.01 * 4 * 144.0);  // within 1% of an isometry's
  EXPECT_GT(report.iterations, 0);
}

TEST(SymmetricDirichlet, AFlippedStartIsRefusedUnchanged) {
  const Grid grid(2);
  std::vector<Vec2> uv = grid.points;
  for (Vec2& p : uv) p[1] = -p[1];  // mirrored: every face flipped
  const std::vector<Vec2> before = uv;
  const SymmetricDirichletReport report = minimise_symmetric_dirichlet(grid.faces, grid.rest, uv);
  EXPECT_EQ(report.iterations, 0);
  EXPECT_TRUE(std::isinf(report.initial_energy));
  EXPECT_EQ(uv, before);
}

// A piece with one and a half turns of angle at a rim vertex: without the scaffold the relaxation
// lays it over itself, as its rest shapes ask; with it the outline stays simple, no triangle flips, and
// the energy still falls from the start's.
TEST(SymmetricDirichlet, TheScaffoldKeepsAnOutlineFromCrossingItself) {
  const testing::PlanarFan fan(4, 36, 3 * 3.14159265358979, 1.6 * 3.14159265358979);
  ASSERT_EQ(testing::crossings_of(fan.start, fan.outline), 0);
  SymmetricDirichletOptions options;
  options.max_iterations = 200;
  std::vector<Vec2> free_uv = fan.start;
  const SymmetricDirichletReport free_report = minimise_symmetric_dirichlet(fan.faces, fan.rest, free_uv, options);
  EXPECT_GT(testing::crossings_of(free_uv, fan.outline), 0);

  std::vector<Vec2> uv = fan.start;
  const SymmetricDirichletReport report = minimise_symmetric_dirichlet_bijective(fan.faces, fan.rest, fan.outline, uv, options);
  EXPECT_FALSE(report.outline_crossed);
  EXPECT_EQ(testing::crossings_of(uv, fan.outline), 0);
  for (const auto& f : fan.faces) EXPECT_GT(doubled_signed_area(uv[f[0]], uv[f[1]], uv[f[2]]), 0.0);
  EXPECT_LT(report.final_energy, 0.9 * report.initial_energy);
  EXPECT_GT(report.final_energy, free_report.final_energy);  // the overlap it may not make had cost less
  EXPECT_GT(report.iterations, 1);
}

TEST(SymmetricDirichlet, ABijectiveRelaxationRefusesAStartThatOverlapsItself) {
  const testing::PlanarFan fan(2, 24, 3 * 3.14159265358979, 3 * 3.14159265358979);
  std::vector<Vec2> uv = fan.developed;
  const SymmetricDirichletReport report = minimise_symmetric_dirichlet_bijective(fan.faces, fan.rest, fan.outline, uv);
  EXPECT_TRUE(report.outline_crossed);
  EXPECT_EQ(report.iterations, 0);
  EXPECT_EQ(uv, fan.developed);
}

}  // namespace
}  // namespace flatcut
