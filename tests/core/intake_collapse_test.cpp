// The intake's collapse of zero-area faces (core/mesh/intake_collapse.cpp): needles lose their short
// edge, caps give their corner to the face across their long edge; no hole is left where a zero-area
// face was, and strict mode still refuses them.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analytic_meshes.h"
#include "core/mesh/intake.h"
#include "core/pipeline/flatten_pipeline.h"
#include "intake_report.h"

namespace flatcut {
namespace {

using testing::find_defect;
using testing::find_repair;
using testing::Soup;

// A flat 4 x 4 grid whose interior vertex (2, 2) is stored at its neighbour (3, 2)'s position: the two
// faces on the edge between them have zero area (needles). Dropping them left a slit; collapsing the
// edge closes it.
TEST(IntakeCollapse, ANeedlesShortEdgeIsCollapsed) {
  Soup grid = testing::grid_surface(4, [](int i, int j) { return Vec3{double(i), double(j), 0}; }, true);
  grid.vertices[2 * 5 + 2] = grid.vertices[3 * 5 + 2];
  const IntakeResult result = build_mesh(grid.polygon_soup());
  ASSERT_EQ(result.mesh.components.size(), 1u);
  EXPECT_EQ(result.mesh.components[0].boundary_loops, 1u);
  EXPECT_EQ(result.mesh.components[0].euler_characteristic, 1);
  EXPECT_EQ(result.mesh.topology.n_faces(), grid.faces.size() - 2);
  EXPECT_EQ(find_repair(result.report, RepairKind::dropped_degenerate), nullptr);
  ASSERT_NE(find_repair(result.report, RepairKind::collapsed_zero_area), nullptr);
  EXPECT_EQ(find_repair(result.report, RepairKind::collapsed_zero_area)->count, 2u);
  EXPECT_EQ(find_defect(result.report, DefectKind::zero_area_face)->count, 2u);
}

// A cap between two faces above and one below: corner c = (1, 0) lies on the cap's long edge a-b.
// Dropping the cap cut the disk in two along a zero-width slit; the face below takes c instead.
TEST(IntakeCollapse, ACapsCornerGoesIntoTheFaceAcross) {
  Soup disk;
  const auto a = disk.add({0, 0, 0}), b = disk.add({2, 0, 0}), c = disk.add({1, 0, 0});
  const auto above = disk.add({1, 1, 0}), below = disk.add({1, -1, 0});
  disk.faces = {{a, c, above}, {c, b, above}, {a, b, c}, {b, a, below}};
  IntakeOptions dropping;
  dropping.mode = IntakeMode::strict;
  EXPECT_THROW(build_mesh(disk.polygon_soup(), dropping), InvalidMeshError);
  const IntakeResult result = build_mesh(disk.polygon_soup());
  ASSERT_EQ(result.mesh.components.size(), 1u);
  EXPECT_EQ(result.mesh.components[0].boundary_loops, 1u);
  EXPECT_EQ(result.mesh.components[0].euler_characteristic, 1);
  EXPECT_EQ(result.mesh.topology.n_faces(), 4u);  // the cap gone, the face below in two halves
  EXPECT_EQ(result.mesh.topology.n_vertices(), 5u);
  EXPECT_EQ(find_defect(result.report, DefectKind::zero_area_face)->elements.faces, (std::vector<std::uint32_t>{2}));
  EXPECT_EQ(find_repair(result.report, RepairKind::dropped_degenerate), nullptr);
}

// Issue 22: a scan whose positions are quantised has rows of zero-area faces near its poles; dropping
// them broke a closed surface into thousands of pieces. A 500k-face sphere rounded to 3e-3 (10 % of
// its faces zero-area) comes out one closed genus-0 piece with no face dropped.
TEST(IntakeCollapse, AQuantisedSphereComesOutClosed) {
  const Soup sphere = testing::quantised_sphere(354, 708, 3e-3);
  ASSERT_GT(sphere.faces.size(), 499'000u);
  const IntakeResult result = build_mesh(sphere.polygon_soup());
  const Defect* zero = find_defect(result.report, DefectKind::zero_area_face);
  ASSERT_NE(zero, nullptr);
  EXPECT_GT(zero->count, sphere.faces.size() / 10);
  ASSERT_EQ(result.mesh.components.size(), 1u);
  EXPECT_EQ(result.mesh.components[0].boundary_loops, 0u);
  EXPECT_EQ(result.mesh.components[0].euler_characteristic, 2);
  EXPECT_EQ(find_repair(result.report, RepairKind::dropped_degenerate), nullptr);
  EXPECT_EQ(find_defect(result.report, DefectKind::non_manifold_vertex), nullptr);
  for (auto v : result.mesh.topology.vertices()) ASSERT_TRUE(result.mesh.topology.is_manifold(v));
}

// And it flattens: a smaller quantised sphere (40k faces, 9 % zero-area) through the whole job. (The
// 500k one does too: 6 pieces, area distortion 0.016, no flipped triangle, 28 s.)
TEST(IntakeCollapse, AQuantisedSphereFlattensAfterRepair) {
  const Soup sphere = testing::quantised_sphere(100, 200, 1e-2);
  const FlattenJobResult result = run_flatten_job(sphere.polygon_soup());
  EXPECT_GT(find_defect(result.cut.intake.report, DefectKind::zero_area_face)->count, sphere.faces.size() / 12);
  EXPECT_EQ(result.cut.intake.mesh.components.size(), 1u);
  EXPECT_EQ(find_repair(result.cut.intake.report, RepairKind::dropped_degenerate), nullptr);
  EXPECT_EQ(result.metrics.flipped_triangles, 0u);
  EXPECT_LT(result.metrics.area_distortion, 0.2);
}

}  // namespace
}  // namespace flatcut
