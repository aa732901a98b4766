// Darts (darts.h): a flat square slit from its rim to its centre and laid out with the slit opened to
// a known angle, whose dart is found with its apex, mouth, legs, opening and depth; and the t-shirt,
// whose strain cuts end inside its pieces as darts with legs of one length.
#include "core/pattern/darts.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "analytic_meshes.h"
#include "core/io/mesh_reader.h"
#include "core/pipeline/flatten_pipeline.h"

namespace flatcut {
namespace {

TEST(Darts, ASlitOpenedToAWedgeIsADartWithItsAngleAndDepth) {
  // The 4 x 4 square at unit spacing, cut along y = 2 from the rim (0, 2) to the centre (2, 2).
  const testing::Soup square = testing::grid_surface(4, [](int i, int j) { return Vec3{double(i), double(j), 0.0}; }, false);
  const IntakeResult intake = build_mesh(square.polygon_soup());
  const MeshGraph graph = build_mesh_graph(intake.mesh);
  const auto vertex_at = [&](double x, double y) {
    for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) {
      if (graph.positions[v][0] == x && graph.positions[v][1] == y) return v;
    }
    return UINT32_MAX;
  };
  const std::uint32_t rim = vertex_at(0, 2), middle = vertex_at(1, 2), centre = vertex_at(2, 2);
  CutGraph cut;
  cut.seam_edge.assign(graph.edge_count(), false);
  cut.seam_edge[graph.edge_between(centre, middle)] = cut.seam_edge[graph.edge_between(middle, rim)] = true;
  cut.seams.push_back({{centre, middle, rim}, SeamReason::user, centre, 0.0});
  const OpenedMesh opened = open_along_seams(graph, cut.seam_edge);
  // The pattern is the square itself, but the copies of the slit above it lifted so that the upper leg
  // leaves the centre at `angle` to the lower one.
  const double angle = 20.0 * std::numbers::pi / 180.0;
  std::vector<Vec2> uv(opened.source_vertex.size());
  for (std::uint32_t f = 0; f < opened.faces.size(); ++f) {
    const auto& corners = graph.faces[f];
    const double centroid_y = (graph.positions[corners[0]][1] + graph.positions[corners[1]][1] + graph.positions[corners[2]][1]) / 3;
    for (std::uint32_t v : opened.faces[f]) {
      const Vec3& p = graph.positions[opened.source_vertex[v]];
      const bool lifted = centroid_y > 2 && p[1] == 2 && p[0] < 2;
      uv[v] = {p[0], lifted ? 2 + (2 - p[0]) * std::tan(angle) : p[1]};
    }
  }
  const std::vector<Dart> darts = find_darts(graph, cut, opened, uv);
  ASSERT_EQ(darts.size(), 1u);
  const Dart& dart = darts[0];
  EXPECT_EQ(dart.seam, 0u);
  EXPECT_EQ(dart.apex, centre);
  EXPECT_EQ(dart.mouth, rim);
  // apex -> mouth runs along -x: the faces on its left are below the slit.
  EXPECT_NEAR(dart.left, 2.0, 1e-12);
  EXPECT_NEAR(dart.right, 2.0 / std::cos(angle), 1e-12);
  EXPECT_NEAR(dart.opening_degrees, 20.0, 1e-9);
  EXPECT_NEAR(dart.depth, std::hypot(2.0, std::tan(angle)), 1e-12);
}

TEST(Darts, TheTShirtsStrainCutsAreDartsWithLegsOfOneLength) {
  const FlattenJobResult result = run_flatten_job(read_mesh_file(std::filesystem::path(FLATCUT_TEST_DATA) / "tshirt.obj"));
  const std::vector<Dart> darts = find_darts(result.cut.graph, result.cut.cut, result.cut.opened, result.flattening.uv);
  ASSERT_FALSE(darts.empty());
  for (const Dart& dart : darts) {
    EXPECT_EQ(result.cut.cut.seams[dart.seam].reason, SeamReason::strain);
    const std::vector<std::uint32_t>& path = result.cut.cut.seams[dart.seam].vertices;
    EXPECT_TRUE(path.front() == dart.apex || path.back() == dart.apex);
    EXPECT_FALSE(result.cut.graph.boundary_vertex[dart.apex]);
    EXPECT_NEAR(dart.left, dart.right, 0.01 * std::max(dart.left, dart.right));  // equal_seam_sides
    EXPECT_GT(dart.depth, 0.0);
    EXPECT_LE(dart.depth, std::max(dart.left, dart.right) + 1e-9);
  }
}

}  // namespace
}  // namespace flatcut
