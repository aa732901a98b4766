// The user's seams (given_seams.h, the `seams` parameter) on meshes whose answer is known: a cylinder
// cut along the generator given, by ids or by two points; a sphere's meridian and equator; a slit inside
// a plate; and every way a given seam can be wrong, each named by its path and point.
#include "core/cut/given_seams.h"

#include <gtest/gtest.h>

#include <numbers>
#include <set>

#include "analytic_meshes.h"
#include "core/pipeline/flatten_pipeline.h"
#include "expect_error.h"

namespace flatcut {
namespace {

using testing::count_seams;
using testing::expect_disks_through_candidates;

constexpr int rings = 8, sides = 24;

GivenSeam by_ids(std::initializer_list<std::uint64_t> ids) {
  GivenSeam seam;
  for (std::uint64_t id : ids) seam.push_back({id, {}});
  return seam;
}

GivenSeam by_points(std::initializer_list<Vec3> points) {
  GivenSeam seam;
  for (const Vec3& p : points) seam.push_back({std::nullopt, p});
  return seam;
}

// The cylinder's generator at side s, bottom to top: the vertex ids r * sides + s.
GivenSeam generator(int s) {
  GivenSeam seam;
  for (int r = 0; r <= rings; ++r) seam.push_back({static_cast<std::uint64_t>(r * sides + s), {}});
  return seam;
}

// Seams along edges and every opened piece a topological disk (without expect_disks_through_candidates's
// check that the curvature candidates are cut, which cuts that leave curvature out do not do).
void expect_disks(const CutJobResult& result) {
  for (const Seam& seam : result.cut.seams) {
    for (std::size_t i = 0; i + 1 < seam.vertices.size(); ++i) {
      EXPECT_NE(result.graph.edge_between(seam.vertices[i], seam.vertices[i + 1]), no_edge)
          << "seam step " << seam.vertices[i] << "-" << seam.vertices[i + 1] << " is not an edge";
    }
  }
  for (std::size_t p = 0; p < result.opened.pieces.size(); ++p) {
    EXPECT_EQ(result.opened.pieces[p].euler_characteristic, 1) << "piece " << p << " is not a disk";
    EXPECT_EQ(result.opened.pieces[p].boundary_loops, 1u) << "piece " << p;
  }
}

// The edges cut, as sorted vertex pairs of the input.
std::set<std::pair<std::uint32_t, std::uint32_t>> cut_edges(const CutJobResult& result) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (std::uint32_t e = 0; e < result.graph.edge_count(); ++e) {
    if (!result.cut.seam_edge[e]) continue;
    const std::uint32_t a = result.intake.mesh.source_vertex[result.graph.edges[e][0]];
    const std::uint32_t b = result.intake.mesh.source_vertex[result.graph.edges[e][1]];
    edges.insert(std::minmax(a, b));
  }
  return edges;
}

TEST(GivenSeams, ACylinderCutAlongTheGivenGeneratorUnrollsIntoOneIsometricPiece) {
  const PolygonSoup cylinder = testing::open_cylinder(rings, sides, 1.0, 2.0).polygon_soup();
  FlattenJobOptions options;
  options.cut.given_seams = {generator(5)};
  options.automatic_cuts = false;
  const FlattenJobResult result = run_flatten_job(cylinder, options);
  expect_disks_through_candidates(result.cut);
  // The given seam joins the two rims, so it is the only cut: no loop join of flatcut's own.
  ASSERT_EQ(result.cut.cut.seams.size(), 1u);
  EXPECT_EQ(result.cut.cut.seams[0].reason, SeamReason::user);
  std::set<std::pair<std::uint32_t, std::uint32_t>> expected;
  for (int r = 0; r < rings; ++r) expected.insert({r * sides + 5, (r + 1) * sides + 5});
  EXPECT_EQ(cut_edges(result.cut), expected);
  ASSERT_EQ(result.cut.opened.pieces.size(), 1u);
  // A cylinder is developable: cut along a generator it unrolls without stretch.
  EXPECT_LT(result.metrics.area_distortion, 1e-3);
  EXPECT_LT(result.metrics.edge_length_distortion, 1e-3);
  EXPECT_EQ(result.metrics.flipped_triangles, 0u);
  EXPECT_EQ(result.piece_reports[0].status, PieceStatus::converged);
}

TEST(GivenSeams, TwoPointsAreJoinedByTheShortestEdgePathBetweenThem) {
  const PolygonSoup cylinder = testing::open_cylinder(rings, sides, 1.0, 2.0).polygon_soup();
  CutJobOptions options;
  // Near (not at) the bottom and top of side 0.
  options.given_seams = {by_points({{1.001, 0.0, -0.001}, {0.999, 0.001, 2.0}})};
  const CutJobResult result = run_cut_job(cylinder, options);
  ASSERT_EQ(result.given.size(), 1u);
  EXPECT_EQ(result.given[0].joined_gaps, 1u);
  std::vector<std::uint32_t> expected;
  for (int r = 0; r <= rings; ++r) expected.push_back(static_cast<std::uint32_t>(r * sides));
  EXPECT_EQ(result.cut.seams[0].vertices, expected);  // the generator, the shortest way up
  expect_disks_through_candidates(result);
}

TEST(GivenSeams, AClosedSphereWithAMeridianNeedsNoSeedCut) {
  constexpr int sphere_rings = 12, sectors = 24;
  const PolygonSoup sphere = testing::quantised_sphere(sphere_rings, sectors, 0.0).polygon_soup();
  CutJobOptions options;
  // North pole (0), down side 0 (ids 1 + (i - 1) * sectors), to the south pole (the last vertex).
  GivenSeam meridian = by_ids({0});
  for (int i = 1; i < sphere_rings; ++i) meridian.push_back({static_cast<std::uint64_t>(1 + (i - 1) * sectors), {}});
  meridian.push_back({static_cast<std::uint64_t>(1 + (sphere_rings - 1) * sectors), {}});
  options.given_seams = {meridian};
  const CutJobResult result = run_cut_job(sphere, options);
  EXPECT_EQ(count_seams(result.cut, SeamReason::closed_seed), 0u);
  EXPECT_EQ(count_seams(result.cut, SeamReason::user), 1u);
  EXPECT_EQ(result.given[0].joined_gaps, 0u);
  ASSERT_EQ(result.opened.pieces.size(), 1u);
  expect_disks_through_candidates(result);
}

TEST(GivenSeams, AClosedEquatorCutsASphereIntoTwoDisks) {
  constexpr int sphere_rings = 12, sectors = 24;
  const PolygonSoup sphere = testing::quantised_sphere(sphere_rings, sectors, 0.0).polygon_soup();
  CutJobOptions options;
  GivenSeam equator;
  const std::uint64_t first = 1 + (sphere_rings / 2 - 1) * sectors;
  for (int j = 0; j <= sectors; ++j) equator.push_back({first + j % sectors, {}});  // ends where it starts
  options.given_seams = {equator};
  options.cut.curvature_cuts = false;
  const CutJobResult result = run_cut_job(sphere, options);
  EXPECT_EQ(count_seams(result.cut, SeamReason::closed_seed), 0u);
  EXPECT_EQ(cut_edges(result).size(), static_cast<std::size_t>(sectors));
  ASSERT_EQ(result.opened.pieces.size(), 2u);
  EXPECT_EQ(result.opened.pieces[0].faces, result.opened.pieces[1].faces);
  expect_disks(result);
}

TEST(GivenSeams, ASlitInsideAPlateIsJoinedToTheRim) {
  const PolygonSoup plate = testing::grid_surface(10, [](int i, int j) { return Vec3{double(i), double(j), 0.0}; }, true).polygon_soup();
  CutJobOptions options;
  const auto id = [](int i, int j) { return static_cast<std::uint64_t>(i * 11 + j); };
  options.given_seams = {by_ids({id(4, 5), id(5, 5), id(6, 5)})};
  const CutJobResult result = run_cut_job(plate, options);
  EXPECT_EQ(count_seams(result.cut, SeamReason::user), 1u);
  EXPECT_EQ(count_seams(result.cut, SeamReason::loop_join), 1u);  // a slit alone would leave an annulus
  ASSERT_EQ(result.opened.pieces.size(), 1u);
  expect_disks_through_candidates(result);
}

TEST(GivenSeams, ASeamOfOneEdgeOnAClosedSurfaceIsGrownToOpenIt) {
  const PolygonSoup sphere = testing::quantised_sphere(8, 12, 0.0).polygon_soup();
  CutJobOptions options;
  options.given_seams = {by_ids({0, 1})};
  options.cut.curvature_cuts = false;
  const CutJobResult result = run_cut_job(sphere, options);
  ASSERT_EQ(result.cut.seams.size(), 1u);
  EXPECT_EQ(result.cut.seams[0].vertices.size(), 3u);
  expect_disks(result);
  // Closed along the same edge (0, 1, 0): one edge still, grown the same way.
  options.given_seams = {by_ids({0, 1, 0})};
  const CutJobResult closed = run_cut_job(sphere, options);
  EXPECT_EQ(cut_edges(closed).size(), 2u);
  ASSERT_EQ(closed.cut.seams[0].vertices.size(), 3u);  // 0, 1 and the edge it grew by
  EXPECT_NE(closed.graph.edge_between(closed.cut.seams[0].vertices[1], closed.cut.seams[0].vertices[2]), no_edge);
  expect_disks(closed);
}

TEST(GivenSeams, EveryWrongSeamIsNamedByItsPathAndPoint) {
  const PolygonSoup cylinder = testing::open_cylinder(rings, sides, 1.0, 2.0).polygon_soup();
  const auto cut_with = [&](std::vector<GivenSeam> seams) {
    CutJobOptions options;
    options.given_seams = std::move(seams);
    return [&cylinder, options] { (void)run_cut_job(cylinder, options); };
  };
  const std::uint64_t vertices = (rings + 1) * sides;
  testing::expect_error(cut_with({generator(0), by_ids({0, vertices})}), "invalid-parameter",
                        "seams: path 1, point 1: vertex 216 does not exist (the mesh has 216 vertices, 0 to 215)");
  testing::expect_error(cut_with({by_points({{1, 0, 0}, {5, 5, 5}})}), "invalid-parameter", "seams: path 0, point 1: the point is not on the mesh");
  testing::expect_error(cut_with({by_ids({3})}), "invalid-parameter", "seams: path 0, point 0: a seam needs two points at least");
  testing::expect_error(cut_with({by_points({{1, 0, 0}, {1.0001, 0, 0}})}), "invalid-parameter", "every point of the seam is the same vertex");
  testing::Soup two = testing::strip(4, 4.0, 1.0);
  testing::Soup other = testing::strip(4, 4.0, 1.0);
  for (Vec3& p : other.vertices) p[2] += 0.5;
  two.append(other);
  const PolygonSoup strips = two.polygon_soup();
  CutJobOptions across;
  across.given_seams = {by_ids({0, static_cast<std::uint64_t>(other.vertices.size())})};
  testing::expect_error([&] { (void)run_cut_job(strips, across); }, "invalid-parameter",
                        "seams: path 0, point 1: the point is on another piece of the mesh than the point before it");
  // Points far apart, over and over: the joining searches are bounded, the seam refused.
  const int n = 120;
  const PolygonSoup plate = testing::grid_surface(n, [](int i, int j) { return Vec3{double(i), double(j), 0.0}; }, true).polygon_soup();
  GivenSeam zigzag;
  for (int i = 0; i < 100; ++i) zigzag.push_back({i % 2 == 0 ? 0u : static_cast<std::uint64_t>((n + 1) * (n + 1) - 1), {}});
  CutJobOptions far_apart;
  far_apart.given_seams = {zigzag};
  testing::expect_error([&] { (void)run_cut_job(plate, far_apart); }, "invalid-parameter",
                        "took more searching than 64 times the mesh's vertices");
  // A vertex on no face the intake kept: an unused one.
  testing::Soup unused = testing::open_cylinder(rings, sides, 1.0, 2.0);
  unused.add({9, 9, 9});
  CutJobOptions to_unused;
  to_unused.given_seams = {by_ids({0, vertices})};
  testing::expect_error([&] { (void)run_cut_job(unused.polygon_soup(), to_unused); }, "invalid-parameter",
                        "seams: path 0, point 1: vertex 216 is on no face the intake kept");
}

}  // namespace
}  // namespace flatcut
