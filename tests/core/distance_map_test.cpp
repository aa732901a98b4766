#include "core/cut/distance_map.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "analytic_meshes.h"

namespace flatcut {
namespace {

MeshGraph graph_of(const testing::Soup& soup) { return build_mesh_graph(build_mesh(soup.polygon_soup()).mesh); }

std::vector<std::uint32_t> boundary_of(const MeshGraph& graph) {
  std::vector<std::uint32_t> seeds;
  for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) {
    if (graph.boundary_vertex[v]) seeds.push_back(v);
  }
  return seeds;
}

double max_error(const std::vector<double>& map, const std::vector<double>& reference) {
  double worst = 0.0;
  for (std::size_t v = 0; v < map.size(); ++v) worst = std::max(worst, std::abs(map[v] - reference[v]));
  return worst;
}

// The paper's Fig. 2 case: the same surface, once with even edges and once with columns crowded to one
// side (edges 30 times shorter there than elsewhere).
const testing::Soup uniform = testing::height_field(24, 1.0, [](double x, double y) { return 0.2 * std::sin(3 * x) * std::cos(2 * y); });
const testing::Soup warped = testing::height_field(24, 1.0, [](double x, double y) { return 0.2 * std::sin(3 * x) * std::cos(2 * y); },
                                                   [](double t) { return std::pow(t, 3.0); });

TEST(DistanceMap, AdaptiveMapIsExactAlongEdgesOnUniformAndWarpedMeshes) {
  for (const auto* soup : {&uniform, &warped}) {
    const MeshGraph graph = graph_of(*soup);
    const auto seeds = boundary_of(graph);
    const auto exact = distance_map(graph, seeds, DistanceMapMethod::exact);
    EXPECT_LT(max_error(distance_map(graph, seeds, DistanceMapMethod::adaptive), exact), 1e-12);
  }
}

TEST(DistanceMap, BasicMapErrsWhereEdgeLengthsDiffer) {
  const MeshGraph even = graph_of(uniform), uneven = graph_of(warped);
  const auto error_on = [](const MeshGraph& graph) {
    const auto seeds = boundary_of(graph);
    const auto exact = distance_map(graph, seeds, DistanceMapMethod::exact);
    const double scale = *std::max_element(exact.begin(), exact.end());
    return max_error(distance_map(graph, seeds, DistanceMapMethod::basic), exact) / scale;
  };
  const double even_error = error_on(even), uneven_error = error_on(uneven);
  // Measured: the relative error is several times larger on the warped mesh.
  EXPECT_GT(uneven_error, 3 * even_error);
  EXPECT_GT(uneven_error, 0.05);
  RecordProperty("basic_relative_error_uniform", std::to_string(even_error));
  RecordProperty("basic_relative_error_warped", std::to_string(uneven_error));
}

TEST(DistanceMap, BasicMapIsExactWhenAllEdgesAreEqual) {
  // A strip of equilateral triangles: hops times the edge length is the distance.
  testing::Soup strip;
  for (int i = 0; i < 20; ++i) {
    strip.add({double(i), 0, 0});
    strip.add({i + 0.5, std::sqrt(3.0) / 2, 0});
  }
  for (std::int64_t i = 0; i + 1 < 20; ++i) {
    strip.faces.push_back({2 * i, 2 * i + 2, 2 * i + 1});
    strip.faces.push_back({2 * i + 1, 2 * i + 2, 2 * i + 3});
  }
  const MeshGraph graph = graph_of(strip);
  const std::vector<std::uint32_t> seeds = {0};
  EXPECT_LT(max_error(distance_map(graph, seeds, DistanceMapMethod::basic), distance_map(graph, seeds, DistanceMapMethod::exact)), 1e-12);
}

TEST(DistanceMap, DistanceIsSymmetric) {
  const MeshGraph graph = graph_of(warped);
  for (auto method : {DistanceMapMethod::adaptive, DistanceMapMethod::exact}) {
    const std::uint32_t a = 3, b = 400;
    const std::vector<std::uint32_t> from_a = {a}, from_b = {b};
    EXPECT_NEAR(distance_map(graph, from_a, method)[b], distance_map(graph, from_b, method)[a], 1e-12);
  }
}

TEST(DistanceMap, UpdateEqualsFullRecomputationAndTouchesLess) {
  const MeshGraph graph = graph_of(warped);
  std::mt19937 random(7);
  for (auto method : {DistanceMapMethod::adaptive, DistanceMapMethod::exact, DistanceMapMethod::basic}) {
    DistanceMap incremental(graph, method);
    std::vector<std::uint32_t> seeds = boundary_of(graph);
    incremental.reset(seeds);
    const std::size_t full_work = incremental.vertices_touched();
    for (int step = 0; step < 5; ++step) {
      // A short path of new seeds, as a cut adds.
      std::vector<std::uint32_t> path = {static_cast<std::uint32_t>(random() % graph.vertex_count())};
      for (int i = 0; i < 4; ++i) path.push_back(graph.neighbours(path.back())[0]);
      incremental.add_seeds(path);
      if (method != DistanceMapMethod::basic) {
        EXPECT_LT(incremental.vertices_touched(), full_work);
      }
      seeds.insert(seeds.end(), path.begin(), path.end());
      EXPECT_LT(max_error(incremental.values(), distance_map(graph, seeds, method)), 1e-12) << to_string(method);
    }
  }
}

TEST(DistanceMap, UnreachablePiecesAreInfinite) {
  testing::Soup two = uniform;
  testing::Soup far = testing::height_field(3, 1.0, [](double, double) { return 5.0; });
  two.append(far);
  const MeshGraph graph = graph_of(two);
  const std::vector<std::uint32_t> seeds = {0};
  for (auto method : {DistanceMapMethod::basic, DistanceMapMethod::adaptive, DistanceMapMethod::exact}) {
    const auto map = distance_map(graph, seeds, method);
    EXPECT_TRUE(std::isinf(map.back())) << to_string(method);
  }
}

TEST(DistanceMap, ParsesMethodNames) {
  EXPECT_EQ(parse_distance_map_method("adaptive"), DistanceMapMethod::adaptive);
  EXPECT_EQ(parse_distance_map_method("fast"), std::nullopt);
}

}  // namespace
}  // namespace flatcut
