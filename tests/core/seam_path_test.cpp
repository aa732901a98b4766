#include "core/cut/seam_path.h"

#include <gtest/gtest.h>

#include "analytic_meshes.h"

namespace flatcut {
namespace {

TEST(SeamPath, SteepestDescentOnAnExactMapIsAShortestPath) {
  const MeshGraph graph = build_mesh_graph(
      build_mesh(testing::height_field(16, 1.0, [](double x, double y) { return 0.3 * x * y; }).polygon_soup()).mesh);
  std::vector<std::uint32_t> seeds;
  for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) {
    if (graph.boundary_vertex[v]) seeds.push_back(v);
  }
  DistanceMap map(graph, DistanceMapMethod::adaptive);
  map.reset(seeds);
  for (std::uint32_t start = 0; start < graph.vertex_count(); start += 7) {
    const SeamPath path = descend_to_seeds(graph, map, start);
    EXPECT_FALSE(path.used_exact_fallback);
    EXPECT_TRUE(map.is_seed(path.vertices.back()));
    double length = 0.0;
    for (std::size_t i = 0; i + 1 < path.vertices.size(); ++i) {
      const std::uint32_t edge = graph.edge_between(path.vertices[i], path.vertices[i + 1]);
      ASSERT_NE(edge, no_edge);
      length += graph.edge_length[edge];
    }
    EXPECT_NEAR(length, map[start], 1e-12);
  }
}

TEST(SeamPath, FallsBackToTheExactPathOnAPlateau) {
  // A strip of 6 vertices 0..5 in a row of triangles; vertex 0 is the seed. The map is flat at 1 on
  // 3, 4, 5, a plateau where descent has nowhere to go.
  testing::Soup strip;
  for (int i = 0; i < 6; ++i) {
    strip.add({double(i), 0, 0});
    strip.add({i + 0.5, 1, 0});
  }
  for (std::int64_t i = 0; i + 1 < 6; ++i) {
    strip.faces.push_back({2 * i, 2 * i + 2, 2 * i + 1});
    strip.faces.push_back({2 * i + 1, 2 * i + 2, 2 * i + 3});
  }
  const MeshGraph graph = build_mesh_graph(build_mesh(strip.polygon_soup()).mesh);
  std::vector<double> weights(graph.vertex_count(), 1.0);
  std::vector<bool> seed(graph.vertex_count(), false);
  weights[0] = 0.0;
  seed[0] = true;
  const SeamPath path = descend_to_seeds(graph, weights, seed, 10);
  EXPECT_TRUE(path.used_exact_fallback);
  EXPECT_EQ(path.vertices.front(), 10u);
  EXPECT_EQ(path.vertices.back(), 0u);
}

TEST(SeamPath, ASeedIsItsOwnPath) {
  const MeshGraph graph = build_mesh_graph(build_mesh(testing::cone(2, 6, 1, 1).polygon_soup()).mesh);
  std::vector<std::uint32_t> seeds = {3};
  DistanceMap map(graph, DistanceMapMethod::exact);
  map.reset(seeds);
  EXPECT_EQ(descend_to_seeds(graph, map, 3).vertices, (std::vector<std::uint32_t>{3}));
}

}  // namespace
}  // namespace flatcut
