#include "core/flatten/foldover_untangling.h"

#include <gtest/gtest.h>

#include <cmath>

#include "planar_grid.h"

namespace flatcut {
namespace {

using testing::PlanarGrid;

std::vector<bool> interior_of(const PlanarGrid& grid) {
  std::vector<bool> movable(grid.points.size());
  for (std::uint32_t v = 0; v < movable.size(); ++v) movable[v] = !grid.on_rim(v);
  return movable;
}

TEST(FoldoverUntangling, AVertexDraggedAcrossItsRingIsPutBack) {
  const PlanarGrid grid(6);
  std::vector<Vec2> uv = grid.points;
  uv[grid.id(3, 3)] = {5.4, 3.2};  // beyond its neighbours: several faces flipped
  ASSERT_LT(grid.min_signed_area(uv), 0.0);
  const UntanglingReport report = untangle_foldovers(grid.faces, grid.rest, interior_of(grid), uv);
  EXPECT_TRUE(report.untangled);
  EXPECT_GT(report.min_det, 0.0);
  EXPECT_GT(grid.min_signed_area(uv), 0.0);
  for (std::uint32_t v = 0; v < uv.size(); ++v) {
    if (grid.on_rim(v)) {
      EXPECT_EQ(uv[v], grid.points[v]) << "vertex " << v << " is held";
    }
  }
  // The rest shapes are the grid's own, so untangled it is the grid again, nearly.
  EXPECT_NEAR(uv[grid.id(3, 3)][0], 3.0, 0.05);
  EXPECT_NEAR(uv[grid.id(3, 3)][1], 3.0, 0.05);
}

TEST(FoldoverUntangling, AFoldWithAFreeRimOpens) {
  // A strip whose right half is folded back over its left half (mirrored about x = 4): every face of
  // that half flipped. Only the left end is held; the fold reaches the free rim, as the flip cuts'
  // folds do.
  const PlanarGrid grid(8);
  std::vector<Vec2> uv = grid.points;
  for (Vec2& p : uv) {
    if (p[0] > 4) p[0] = 8 - p[0];
  }
  std::vector<bool> movable(uv.size(), true);
  for (int j = 0; j <= grid.n; ++j) movable[grid.id(0, j)] = false;
  ASSERT_LT(grid.min_signed_area(uv), 0.0);
  const UntanglingReport report = untangle_foldovers(grid.faces, grid.rest, movable, uv);
  EXPECT_TRUE(report.untangled);
  EXPECT_GT(grid.min_signed_area(uv), 0.0);
  // Opened out, the strip is nearly as long as it is at rest.
  EXPECT_GT(uv[grid.id(8, 4)][0], 6.0);
}

TEST(FoldoverUntangling, AnUntangledLayoutStaysWhereItIs) {
  const PlanarGrid grid(5);
  std::vector<Vec2> uv = grid.points;
  const UntanglingReport report = untangle_foldovers(grid.faces, grid.rest, std::vector<bool>(uv.size(), true), uv);
  EXPECT_TRUE(report.untangled);
  // The search stops on the energy, which is flat to second order here: it may drift by a little.
  EXPECT_NEAR(report.min_det, 1.0, 1e-3);
  for (std::uint32_t v = 0; v < uv.size(); ++v) {
    EXPECT_NEAR(uv[v][0], grid.points[v][0], 1e-3);
    EXPECT_NEAR(uv[v][1], grid.points[v][1], 1e-3);
  }
}

TEST(FoldoverUntangling, FacesWithNoMovableCornerAreLeftAlone) {
  const PlanarGrid grid(4);
  std::vector<Vec2> uv = grid.points;
  for (Vec2& p : uv) p[1] = -p[1];  // mirrored: every face flipped
  std::vector<bool> movable(uv.size(), false);
  const std::vector<Vec2> before = uv;
  const UntanglingReport report = untangle_foldovers(grid.faces, grid.rest, movable, uv);
  EXPECT_TRUE(report.untangled);  // no face takes part
  EXPECT_EQ(uv, before);
}

TEST(FoldoverUntangling, AHeldRimTurnedInsideOutCannotBeUntangledAndTheSearchEnds) {
  // The rim mirrored and held: whatever the interior does, the faces along the rim keep the wrong
  // orientation. The search must see that it has stalled, give up long before its cap and say so.
  const PlanarGrid grid(4);
  std::vector<Vec2> uv = grid.points;
  for (Vec2& p : uv) p[1] = -p[1];
  const UntanglingOptions options;
  const UntanglingReport report = untangle_foldovers(grid.faces, grid.rest, interior_of(grid), uv, options);
  EXPECT_FALSE(report.untangled);
  EXPECT_LE(report.min_det, 0.0);
  EXPECT_LT(report.rounds, options.max_rounds / 2);
  EXPECT_LE(report.steps, report.rounds * options.max_steps_per_round);
}

}  // namespace
}  // namespace flatcut
