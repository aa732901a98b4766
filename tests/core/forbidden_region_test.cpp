// Forbidden regions (forbidden_region.h, the `forbidden` parameter) on meshes whose cuts are known: a
// cone's apex cut, a cylinder's loop join, a sphere's seed, a torus's handle loops and a hemisphere's
// strain cuts each keep out of the region where the topology lets them, and say so where it does not;
// the region's items, and each way one can be wrong, named.
#include "core/cut/forbidden_region.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analytic_meshes.h"
#include "core/pipeline/flatten_pipeline.h"
#include "expect_error.h"

namespace flatcut {
namespace {

using testing::count_seams;

// The seams of flatcut's own choosing that pass a vertex marked in `region` (the cut's own forbidden
// region unless given: a cut made without one is measured against another job's).
std::size_t automatic_seams_through(const CutGraph& cut, const std::vector<bool>* region = nullptr) {
  const std::vector<bool>& marked = region ? *region : cut.forbidden;
  return static_cast<std::size_t>(std::count_if(cut.seams.begin(), cut.seams.end(), [&](const Seam& seam) {
    if (seam.reason == SeamReason::user || seam.reason == SeamReason::file) return false;
    return std::any_of(seam.vertices.begin(), seam.vertices.end(), [&](std::uint32_t v) { return marked[v]; });
  }));
}

ForbiddenRegion faces(std::uint64_t first, std::uint64_t last) {
  ForbiddenRegion region;
  region.faces.push_back({first, last});
  return region;
}

ForbiddenRegion vertices(std::uint64_t first, std::uint64_t last) {
  ForbiddenRegion region;
  region.vertices.push_back({first, last});
  return region;
}

ForbiddenRegion ball(const Vec3& centre, double radius) {
  ForbiddenRegion region;
  region.balls.push_back({centre, radius});
  return region;
}

void expect_disks(const CutJobResult& result) {
  for (std::size_t p = 0; p < result.opened.pieces.size(); ++p) {
    EXPECT_EQ(result.opened.pieces[p].euler_characteristic, 1) << "piece " << p << " is not a disk";
    EXPECT_EQ(result.opened.pieces[p].boundary_loops, 1u) << "piece " << p;
  }
}

CutJobOptions forbidding(ForbiddenRegion region) {
  CutJobOptions options;
  options.forbidden = std::move(region);
  return options;
}

TEST(ForbiddenRegion, FacesVerticesAndBallsMarkTheirVertices) {
  // A 4 x 4 plate in the plane: vertex i * 5 + j at (i, j, 0); faces 0 and 1 the first cell's two.
  const PolygonSoup plate = testing::grid_surface(4, [](int i, int j) { return Vec3{double(i), double(j), 0.0}; }, false).polygon_soup();
  const CutJobResult result = run_cut_job(plate, forbidding([] {
    ForbiddenRegion region = faces(0, 1);
    region.vertices.push_back({24, 24});
    region.balls.push_back({{2.0, 2.0, 0.0}, 1.01});
    return region;
  }()));
  const std::vector<bool>& forbidden = result.cut.forbidden;
  ASSERT_EQ(forbidden.size(), 25u);
  std::vector<std::uint32_t> marked;
  for (std::uint32_t v = 0; v < forbidden.size(); ++v) {
    if (forbidden[v]) marked.push_back(result.intake.mesh.source_vertex[v]);
  }
  std::sort(marked.begin(), marked.end());
  // The first cell's corners 0, 5, 6, 1; vertex 24; the centre 12 and its four neighbours 7, 11, 13, 17.
  EXPECT_EQ(marked, (std::vector<std::uint32_t>{0, 1, 5, 6, 7, 11, 12, 13, 17, 24}));
}

TEST(ForbiddenRegion, EachItemThatIsWrongIsNamed) {
  const PolygonSoup plate = testing::grid_surface(4, [](int i, int j) { return Vec3{double(i), double(j), 0.0}; }, false).polygon_soup();
  testing::expect_error([&] { (void)run_cut_job(plate, forbidding(faces(30, 40))); }, "invalid-parameter",
                        "forbidden: faces 30-40: face 32 does not exist (the mesh has 32 faces, 0 to 31)");
  testing::expect_error([&] { (void)run_cut_job(plate, forbidding(vertices(25, 25))); }, "invalid-parameter",
                        "forbidden: vertices 25: vertex 25 does not exist (the mesh has 25 vertices, 0 to 24)");
  testing::expect_error([&] { (void)run_cut_job(plate, forbidding([] {
                          ForbiddenRegion region = ball({2.0, 2.0, 0.0}, 0.5);
                          region.balls.push_back({{2.0, 2.0, 5.0}, 1.0});
                          return region;
                        }())); },
                        "invalid-parameter", "forbidden: ball 1: no vertex of the mesh is within its radius");
}

TEST(ForbiddenRegion, ACurvatureCutGoesRoundIt) {
  // A cone's one candidate, its apex, is cut down a generator to the rim.
  constexpr int rings = 8, sectors = 16;
  const PolygonSoup cone = testing::cone(rings, sectors, 1.0, 1.0).polygon_soup();
  const CutJobResult free = run_cut_job(cone);
  ASSERT_EQ(count_seams(free.cut, SeamReason::curvature), 1u);
  const std::vector<std::uint32_t>& straight = free.cut.seams[0].vertices;
  ASSERT_EQ(straight.size(), static_cast<std::size_t>(rings + 1));
  // Forbid the middle of that generator: the cut still runs from the apex to the rim, round it.
  const std::uint32_t middle = free.intake.mesh.source_vertex[straight[rings / 2]];
  const CutJobResult result = run_cut_job(cone, forbidding(vertices(middle, middle)));
  ASSERT_EQ(count_seams(result.cut, SeamReason::curvature), 1u);
  EXPECT_EQ(result.cut.seams[0].vertices.front(), straight.front());
  EXPECT_EQ(automatic_seams_through(free.cut, &result.cut.forbidden), 1u);
  EXPECT_EQ(automatic_seams_through(result.cut), 0u);
  EXPECT_EQ(result.cut.forbidden_crossings, 0u);
  expect_disks(result);
  // The apex itself forbidden: no curvature cut at all, and the cone stays one disk.
  const CutJobResult apex = run_cut_job(cone, forbidding(vertices(0, 0)));
  EXPECT_EQ(count_seams(apex.cut, SeamReason::curvature), 0u);
  EXPECT_TRUE(apex.cut.candidates.empty());
  expect_disks(apex);
}

TEST(ForbiddenRegion, ALoopJoinGoesRoundItOrCrossesAndSaysSo) {
  constexpr int rings = 8, sides = 24;
  const PolygonSoup cylinder = testing::open_cylinder(rings, sides, 1.0, 2.0).polygon_soup();
  const CutJobResult free = run_cut_job(cylinder);
  ASSERT_EQ(count_seams(free.cut, SeamReason::loop_join), 1u);
  // A ball round the middle of the join free of the region took.
  const std::vector<std::uint32_t>& join = free.cut.seams[0].vertices;
  const Vec3 middle = free.graph.positions[join[join.size() / 2]];
  const CutJobResult round = run_cut_job(cylinder, forbidding(ball(middle, 0.5)));
  ASSERT_EQ(count_seams(round.cut, SeamReason::loop_join), 1u);
  EXPECT_EQ(automatic_seams_through(free.cut, &round.cut.forbidden), 1u);
  EXPECT_EQ(automatic_seams_through(round.cut), 0u);
  EXPECT_EQ(round.cut.forbidden_crossings, 0u);
  expect_disks(round);
  // A whole ring forbidden parts the rims: the join must cross it, and is counted.
  const auto ring = static_cast<std::uint64_t>(rings / 2 * sides);
  const CutJobResult across = run_cut_job(cylinder, forbidding(vertices(ring, ring + sides - 1)));
  ASSERT_EQ(count_seams(across.cut, SeamReason::loop_join), 1u);
  EXPECT_EQ(across.cut.forbidden_crossings, 1u);
  expect_disks(across);
}

TEST(ForbiddenRegion, AClosedSurfaceIsSeededOutsideIt) {
  const PolygonSoup sphere = testing::quantised_sphere(12, 24, 0.0).polygon_soup();
  CutJobOptions options;
  options.cut.curvature_cuts = false;
  const CutJobResult free = run_cut_job(sphere, options);
  ASSERT_EQ(count_seams(free.cut, SeamReason::closed_seed), 1u);
  const Vec3 apex = free.graph.positions[free.cut.seams[0].vertices[0]];
  options.forbidden = ball(apex, 0.6);
  const CutJobResult result = run_cut_job(sphere, options);
  ASSERT_EQ(count_seams(result.cut, SeamReason::closed_seed), 1u);
  EXPECT_EQ(automatic_seams_through(free.cut, &result.cut.forbidden), 1u);
  EXPECT_EQ(automatic_seams_through(result.cut), 0u);
  expect_disks(result);
  // All of it forbidden: the seed is cut all the same, and counted.
  options.forbidden = ball({0.0, 0.0, 0.0}, 2.0);
  const CutJobResult everywhere = run_cut_job(sphere, options);
  ASSERT_EQ(count_seams(everywhere.cut, SeamReason::closed_seed), 1u);
  EXPECT_EQ(everywhere.cut.forbidden_crossings, 1u);
  expect_disks(everywhere);
}

TEST(ForbiddenRegion, HandleLoopsKeepOutOfItWhereTheTopologyLets) {
  const PolygonSoup torus = testing::torus(24, 12, 2.0, 0.5).polygon_soup();
  const CutJobResult free = run_cut_job(torus);
  ASSERT_GE(count_seams(free.cut, SeamReason::handle), 2u);
  // A ball over a stretch of the handle loops free of the region took.
  for (const Seam& seam : free.cut.seams) {
    if (seam.reason != SeamReason::handle) continue;
    const Vec3 on_loop = free.graph.positions[seam.vertices[seam.vertices.size() / 2]];
    const CutJobResult result = run_cut_job(torus, forbidding(ball(on_loop, 0.3)));
    EXPECT_GE(automatic_seams_through(free.cut, &result.cut.forbidden), 1u);
    EXPECT_EQ(automatic_seams_through(result.cut), 0u);
    EXPECT_EQ(result.cut.forbidden_crossings, 0u);
    expect_disks(result);
  }
  // A whole meridian circle (i = 0) forbidden: a loop round the torus must cross it.
  const CutJobResult across = run_cut_job(torus, forbidding(vertices(0, 11)));
  EXPECT_GE(across.cut.forbidden_crossings, 1u);
  expect_disks(across);
}

TEST(ForbiddenRegion, StrainAndFlipCutsKeepOutOfItAndThePieceSaysSo) {
  // The hemisphere needs cuts to meet 5 %; its pole (the cuts' farthest sources) forbidden.
  const PolygonSoup cap = testing::spherical_cap(24).polygon_soup();
  FlattenJobOptions free_options;
  free_options.max_strain = 0.01;
  const FlattenJobResult free = run_flatten_job(cap, free_options);
  for (CutStrategy strategy : {CutStrategy::strain, CutStrategy::flips, CutStrategy::automatic}) {
    SCOPED_TRACE(to_string(strategy));
    FlattenJobOptions options;
    options.strategy = strategy;
    options.max_strain = 0.01;
    options.cut.forbidden = ball({0.0, 0.0, 1.0}, 0.35);
    const FlattenJobResult result = run_flatten_job(cap, options);
    EXPECT_EQ(automatic_seams_through(result.cut.cut), 0u);
    EXPECT_EQ(result.cut.cut.forbidden_crossings, 0u);
    if (strategy != CutStrategy::strain) continue;
    EXPECT_GT(automatic_seams_through(free.cut.cut, &result.cut.cut.forbidden), 0u);
    EXPECT_GT(count_seams(result.cut.cut, SeamReason::strain), 0u);
    // The piece that holds the pole is over a bound that tight, and names the region.
    const std::uint32_t pole_piece = [&] {
      for (std::size_t f = 0; f < result.cut.opened.faces.size(); ++f) {
        for (std::uint32_t v : result.cut.opened.faces[f]) {
          if (result.cut.cut.forbidden[result.cut.opened.source_vertex[v]]) return result.cut.opened.piece[f];
        }
      }
      return UINT32_MAX;
    }();
    ASSERT_NE(pole_piece, UINT32_MAX);
    const PieceReport& report = result.piece_reports[pole_piece];
    EXPECT_EQ(report.status, PieceStatus::bound_not_met);
    EXPECT_EQ(report.why.rfind("forbidden region: no cut may pass ", 0), 0u) << report.why;
  }
}

TEST(ForbiddenRegion, TheUsersOwnSeamsMayCrossIt) {
  constexpr int rings = 8, sides = 24;
  const PolygonSoup cylinder = testing::open_cylinder(rings, sides, 1.0, 2.0).polygon_soup();
  CutJobOptions options = forbidding(vertices(0, static_cast<std::uint64_t>((rings + 1) * sides - 1)));
  GivenSeam generator;
  for (int r = 0; r <= rings; ++r) generator.push_back({static_cast<std::uint64_t>(r * sides), {}});
  options.given_seams = {generator};
  const CutJobResult result = run_cut_job(cylinder, options);
  EXPECT_EQ(count_seams(result.cut, SeamReason::user), 1u);
  EXPECT_EQ(count_seams(result.cut, SeamReason::loop_join), 0u);  // the given seam joins the rims
  EXPECT_EQ(result.cut.forbidden_crossings, 0u);
  expect_disks(result);
}

}  // namespace
}  // namespace flatcut
