#include "core/cut/open_along_seams.h"

#include <gtest/gtest.h>

#include "analytic_meshes.h"

namespace flatcut {
namespace {

MeshGraph graph_of(const testing::Soup& soup) { return build_mesh_graph(build_mesh(soup.polygon_soup()).mesh); }

std::uint32_t edge_id(const MeshGraph& graph, std::uint32_t a, std::uint32_t b) {
  const std::uint32_t edge = graph.edge_between(a, b);
  if (edge == no_edge) ADD_FAILURE() << "no edge " << a << "-" << b;
  return edge == no_edge ? 0 : edge;
}

TEST(OpenAlongSeams, NoSeamsKeepsTheMesh) {
  const MeshGraph graph = graph_of(testing::height_field(4, 1.0, [](double, double) { return 0.0; }));
  const OpenedMesh opened = open_along_seams(graph, std::vector<bool>(graph.edge_count(), false));
  EXPECT_EQ(opened.source_vertex.size(), graph.vertex_count());
  for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) EXPECT_EQ(opened.source_vertex[v], v);
  for (std::size_t f = 0; f < graph.face_count(); ++f) EXPECT_EQ(opened.faces[f], graph.faces[f]);
  ASSERT_EQ(opened.pieces.size(), 1u);
  EXPECT_EQ(opened.pieces[0].euler_characteristic, 1);
}

TEST(OpenAlongSeams, ASlitFromTheBoundaryDuplicatesItsInnerVertices) {
  // A 4 x 4 grid, slit along the middle row from the boundary vertex (0, 2) to the centre (2, 2).
  const MeshGraph graph = graph_of(testing::height_field(4, 1.0, [](double, double) { return 0.0; }));
  std::vector<bool> seams(graph.edge_count(), false);
  seams[edge_id(graph, 2, 7)] = seams[edge_id(graph, 7, 12)] = true;
  const OpenedMesh opened = open_along_seams(graph, seams);
  // Vertex 2 (boundary) and 7 split in two; the slit's tip, 12, does not.
  EXPECT_EQ(opened.source_vertex.size(), graph.vertex_count() + 2);
  ASSERT_EQ(opened.pieces.size(), 1u);
  EXPECT_EQ(opened.pieces[0].euler_characteristic, 1);
  EXPECT_EQ(opened.pieces[0].boundary_loops, 1u);
  for (std::size_t f = 0; f < graph.face_count(); ++f) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(opened.source_vertex[opened.faces[f][static_cast<std::size_t>(k)]], graph.faces[f][static_cast<std::size_t>(k)]);
  }
}

TEST(OpenAlongSeams, ACutAcrossSeparatesPieces) {
  const MeshGraph graph = graph_of(testing::height_field(4, 1.0, [](double, double) { return 0.0; }));
  std::vector<bool> seams(graph.edge_count(), false);
  for (std::uint32_t j = 0; j < 4; ++j) seams[edge_id(graph, 10 + j, 11 + j)] = true;  // the row x = 2
  const OpenedMesh opened = open_along_seams(graph, seams);
  ASSERT_EQ(opened.pieces.size(), 2u);
  EXPECT_EQ(opened.pieces[0].faces + opened.pieces[1].faces, graph.face_count());
}

}  // namespace
}  // namespace flatcut
