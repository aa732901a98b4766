#include "core/cut/cut_graph.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "analytic_meshes.h"
#include "core/mesh/vector_math.h"
#include "core/pipeline/cut_pipeline.h"

namespace flatcut {
namespace {

using testing::count_seams;
using testing::expect_disks_through_candidates;

CutOptions with_map(DistanceMapMethod method) {
  CutOptions options;
  options.map = method;
  return options;
}

CutOptions with_ratio(double ratio) {
  CutOptions options;
  options.epsilon_ratio = ratio;
  return options;
}

CutJobResult cut(const testing::Soup& soup, CutOptions options = {}) {
  CutJobOptions job;
  job.cut = options;
  return run_cut_job(soup.polygon_soup(), job);
}

TEST(CutGraph, ConeApexIsTheOneCandidateAndItsCutReachesTheBoundary) {
  for (auto method : {DistanceMapMethod::adaptive, DistanceMapMethod::basic, DistanceMapMethod::exact}) {
    const CutJobResult result = cut(testing::cone(6, 12, 1.0, 0.8), with_map(method));
    ASSERT_EQ(result.cut.candidates, (std::vector<std::uint32_t>{0}));
    ASSERT_EQ(result.cut.seams.size(), 1u);
    const Seam& seam = result.cut.seams[0];
    EXPECT_EQ(seam.reason, SeamReason::curvature);
    EXPECT_EQ(seam.vertex, 0u);
    EXPECT_EQ(seam.vertices.front(), 0u);
    EXPECT_TRUE(result.graph.boundary_vertex[seam.vertices.back()]);
    // Straight down a generator: 6 edges from the apex to the rim.
    EXPECT_EQ(seam.vertices.size(), 7u);
    expect_disks_through_candidates(result);
  }
}

TEST(CutGraph, BumpCutsItsPeakToTheNearestBoundary) {
  const auto bump = testing::height_field(20, 2.0, [](double x, double y) {
    return 0.6 * std::exp(-8 * ((x - 1.3) * (x - 1.3) + (y - 1.0) * (y - 1.0)));
  });
  const CutJobResult result = cut(bump);
  EXPECT_FALSE(result.cut.candidates.empty());
  EXPECT_EQ(count_seams(result.cut, SeamReason::curvature), result.cut.seams.size());
  expect_disks_through_candidates(result);
  // The peak is 0.7 from the side x = 2 and at least 1.0 from the others in the plane: every cut ends on
  // that side, having run 0.7 plus the bump's slope (0.94), less than the plane distance to any other.
  for (const Seam& seam : result.cut.seams) {
    const Vec3& end = result.graph.positions[seam.vertices.back()];
    EXPECT_NEAR(end[0], 2.0, 1e-12) << "a cut from vertex " << seam.vertex << " ends at x = " << end[0];
    double length = 0.0;
    for (std::size_t i = 0; i + 1 < seam.vertices.size(); ++i) {
      length += distance(result.graph.positions[seam.vertices[i]], result.graph.positions[seam.vertices[i + 1]]);
    }
    EXPECT_LT(length, 1.0);
  }
}

TEST(CutGraph, FlatPatchAndSaddleGetNoCuts) {
  for (const auto& soup : {testing::height_field(10, 1.0, [](double, double) { return 0.0; }),
                           testing::height_field(10, 2.0, [](double x, double y) { return 0.3 * ((x - 1) * (x - 1) - (y - 1) * (y - 1)); })}) {
    const CutJobResult result = cut(soup);
    EXPECT_TRUE(result.cut.candidates.empty());
    EXPECT_TRUE(result.cut.seams.empty());
    ASSERT_EQ(result.opened.pieces.size(), 1u);
    expect_disks_through_candidates(result);
  }
}

TEST(CutGraph, OpenCylinderGetsOneLoopJoin) {
  const CutJobResult result = cut(testing::open_cylinder(6, 16, 1.0, 2.0));
  EXPECT_TRUE(result.cut.candidates.empty());
  ASSERT_EQ(result.cut.seams.size(), 1u);
  EXPECT_EQ(result.cut.seams[0].reason, SeamReason::loop_join);
  // The shortest join runs straight along the axis: 6 edges.
  EXPECT_EQ(result.cut.seams[0].vertices.size(), 7u);
  expect_disks_through_candidates(result);
}

TEST(CutGraph, CubeIsCutThroughAllEightCornersIntoOneDisk) {
  const CutJobResult result = cut(testing::symmetric_cube());
  EXPECT_EQ(result.cut.candidates.size(), 8u);
  EXPECT_EQ(count_seams(result.cut, SeamReason::closed_seed), 1u);
  EXPECT_EQ(result.opened.pieces.size(), 1u);
  expect_disks_through_candidates(result);
}

TEST(CutGraph, ClosedPieceWithOneCandidateStillOpens) {
  // A double cone (spindle): its sharp upper apex is the only candidate, on the initial cut edge.
  testing::Soup spindle = testing::cone(4, 10, 1.0, 3.0);
  // Both cones' rims sit at z = 0 at the same points, so the intake welds them into one closed surface.
  spindle.append(testing::cone(4, 10, 1.0, -0.5));
  const CutJobResult result = cut(spindle);
  EXPECT_EQ(result.intake.mesh.components.size(), 1u);
  EXPECT_EQ(result.intake.mesh.components[0].boundary_loops, 0u);
  expect_disks_through_candidates(result);
}

TEST(CutGraph, TorusHandlesAreCutIntoOneDisk) {
  const CutJobResult result = cut(testing::torus(24, 12, 2.0, 0.7));
  EXPECT_EQ(count_seams(result.cut, SeamReason::handle), 2u);
  EXPECT_EQ(result.opened.pieces.size(), 1u);
  expect_disks_through_candidates(result);
}

TEST(CutGraph, TwoHoledSurfaceGetsFourHandleCuts) {
  const CutJobResult result = cut(testing::two_holed_slab());
  ASSERT_EQ(result.intake.mesh.components.size(), 1u);
  EXPECT_EQ(result.intake.mesh.components[0].genus, 2);
  EXPECT_EQ(count_seams(result.cut, SeamReason::handle), 4u);
  EXPECT_EQ(result.opened.pieces.size(), 1u);
  expect_disks_through_candidates(result);
}

TEST(CutGraph, SeveralComponentsAreEachCutToADisk) {
  testing::Soup soup = testing::cone(5, 10, 1.0, 0.7);
  testing::Soup cylinder = testing::open_cylinder(4, 12, 0.5, 1.0);
  for (auto& p : cylinder.vertices) p[0] += 5;
  testing::Soup cube = testing::symmetric_cube();
  for (auto& p : cube.vertices) p[1] += 5;
  soup.append(cylinder);
  soup.append(cube);
  const CutJobResult result = cut(soup);
  EXPECT_EQ(result.intake.mesh.components.size(), 3u);
  EXPECT_EQ(result.opened.pieces.size(), 3u);
  EXPECT_EQ(count_seams(result.cut, SeamReason::loop_join), 1u);
  EXPECT_EQ(count_seams(result.cut, SeamReason::closed_seed), 1u);
  expect_disks_through_candidates(result);
}

TEST(CutGraph, EpsilonControlsTheCandidates) {
  const auto bumpy = testing::height_field(24, 2.0, [](double x, double y) { return 0.1 * std::sin(4 * x) * std::sin(4 * y); });
  const CutJobResult strict = cut(bumpy, with_ratio(0.95));
  const CutJobResult loose = cut(bumpy, with_ratio(0.3));
  EXPECT_LT(strict.cut.candidates.size(), loose.cut.candidates.size());
  EXPECT_NEAR(strict.cut.epsilon, 0.95 * strict.cut.kappa_max, 1e-12);
  CutOptions absolute_threshold;
  absolute_threshold.epsilon = 1e9;
  const CutJobResult absolute = cut(bumpy, absolute_threshold);
  EXPECT_TRUE(absolute.cut.candidates.empty());
  expect_disks_through_candidates(loose);
}

TEST(CutGraph, EvenlySpreadCurvatureIsNotCutWhenAShareIsSet) {
  const testing::Soup cap = testing::spherical_cap(24);
  const CutJobResult every = cut(cap);
  const auto interior = static_cast<std::size_t>(std::count(every.graph.boundary_vertex.begin(), every.graph.boundary_vertex.end(), false));
  ASSERT_GT(every.cut.candidates.size(), interior / 2);  // curvature everywhere, as on any sphere
  EXPECT_GT(count_seams(every.cut, SeamReason::curvature), interior / 4);
  EXPECT_FALSE(every.cut.curvature_spread);
  CutOptions capped;
  capped.max_candidate_share = 0.1;
  const CutJobResult spread = cut(cap, capped);
  EXPECT_TRUE(spread.cut.curvature_spread);
  EXPECT_TRUE(spread.cut.seams.empty());  // a disk already
  EXPECT_EQ(spread.cut.candidates, every.cut.candidates);  // still reported
  // A peak stays under the share and is cut as before; so are a polyhedron's few corners, all of its
  // vertices though they are.
  const CutJobResult cone = cut(testing::cone(6, 12, 1.0, 0.8), capped);
  EXPECT_FALSE(cone.cut.curvature_spread);
  EXPECT_EQ(count_seams(cone.cut, SeamReason::curvature), 1u);
  const CutJobResult cube = cut(testing::symmetric_cube(), capped);
  EXPECT_EQ(cube.cut.candidates.size(), 8u);
  EXPECT_FALSE(cube.cut.curvature_spread);
  EXPECT_GT(count_seams(cube.cut, SeamReason::curvature), 0u);
}

TEST(CutGraph, AllMapsGiveDisksAndTheExactMapsAgree) {
  const auto bumpy = testing::height_field(20, 2.0, [](double x, double y) { return 0.1 * std::sin(4 * x) * std::sin(3 * y); },
                                           [](double t) { return t * t; });
  const CutJobResult adaptive = cut(bumpy, with_map(DistanceMapMethod::adaptive));
  const CutJobResult exact = cut(bumpy, with_map(DistanceMapMethod::exact));
  const CutJobResult basic = cut(bumpy, with_map(DistanceMapMethod::basic));
  EXPECT_EQ(adaptive.cut.seam_edge, exact.cut.seam_edge);
  for (const auto* result : {&adaptive, &exact, &basic}) expect_disks_through_candidates(*result);
}

}  // namespace
}  // namespace flatcut
