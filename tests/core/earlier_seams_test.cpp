// Re-flattening with an earlier result's seams (earlier_seams.h, seams_from result): a sphere cut and
// flattened, then squashed into an ellipsoid, comes out in the same pieces along the same seams; a mesh
// whose triangles differ is refused, saying how.
#include "core/cut/earlier_seams.h"

#include <gtest/gtest.h>

#include <set>

#include "analytic_meshes.h"
#include "core/pipeline/flatten_pipeline.h"
#include "expect_error.h"

namespace flatcut {
namespace {

// The result's seams and triangles by input ids, as document::earlier_seams() reads them from its
// document.
EarlierSeams earlier_of(const FlattenJobResult& result) {
  EarlierSeams earlier;
  const auto& source = result.cut.intake.mesh.source_vertex;
  for (const Seam& seam : result.cut.cut.seams) {
    GivenSeam path;
    for (std::uint32_t v : seam.vertices) path.push_back({source[v], {}});
    earlier.paths.push_back(path);
  }
  for (const auto& face : result.cut.graph.faces) earlier.triangles.push_back({source[face[0]], source[face[1]], source[face[2]]});
  return earlier;
}

// Per piece, its input faces: the pieces as sets of faces, whatever their order.
std::set<std::set<std::uint32_t>> pieces_of(const FlattenJobResult& result) {
  std::vector<std::set<std::uint32_t>> faces(result.cut.opened.pieces.size());
  for (std::size_t f = 0; f < result.cut.opened.faces.size(); ++f) {
    faces[result.cut.opened.piece[f]].insert(result.cut.intake.mesh.source_face[f]);
  }
  return {faces.begin(), faces.end()};
}

TEST(EarlierSeams, AnEditedMeshComesOutInTheSamePieces) {
  const testing::Soup sphere = testing::quantised_sphere(16, 32, 0.0);
  const FlattenJobResult first = run_flatten_job(sphere.polygon_soup(), {});
  ASSERT_GT(first.cut.cut.seams.size(), 1u);
  testing::Soup edited = sphere;
  for (Vec3& p : edited.vertices) p = {1.3 * p[0], p[1], 0.6 * p[2]};
  FlattenJobOptions options;
  options.cut.seams_from = SeamsFrom::result;
  options.cut.earlier = earlier_of(first);
  options.automatic_cuts = false;
  const FlattenJobResult again = run_flatten_job(edited.polygon_soup(), options);
  EXPECT_EQ(pieces_of(again), pieces_of(first));
  EXPECT_EQ(again.cut.cut.seam_edge, first.cut.cut.seam_edge);
  EXPECT_EQ(again.cut.cut.seams.size(), first.cut.cut.seams.size());
  // Flattened anew: the squashed sphere's pattern is not the round one's.
  EXPECT_NE(again.flattening.uv, first.flattening.uv);
  EXPECT_EQ(again.metrics.flipped_triangles, 0u);
}

TEST(EarlierSeams, AMeshOfOtherTrianglesIsRefusedSayingHow) {
  const testing::Soup sphere = testing::quantised_sphere(8, 16, 0.0);
  const FlattenJobResult first = run_flatten_job(sphere.polygon_soup(), {});
  FlattenJobOptions options;
  options.cut.seams_from = SeamsFrom::result;
  options.cut.earlier = earlier_of(first);
  // One face fewer.
  testing::Soup fewer = sphere;
  fewer.faces.pop_back();
  testing::expect_error([&] { (void)run_flatten_job(fewer.polygon_soup(), options); }, "invalid-parameter",
                        "seams_result: the mesh's connectivity differs from the earlier result's: it has 223 triangles where the "
                        "earlier result has 224");
  // As many faces, two of them other triangles: faces 16 (p, q, r) and 17 (p, r, s) are a quad of the
  // first band, its diagonal flipped to (p, q, s) and (q, r, s).
  testing::Soup rewired = sphere;
  const auto p = rewired.faces[16][0], q = rewired.faces[16][1], r = rewired.faces[16][2], s = rewired.faces[17][2];
  ASSERT_EQ(rewired.faces[17][1], r);
  rewired.faces[16] = {p, q, s};
  rewired.faces[17] = {q, r, s};
  testing::expect_error([&] { (void)run_flatten_job(rewired.polygon_soup(), options); }, "invalid-parameter",
                        "seams_result: the mesh's connectivity differs from the earlier result's: its triangle (");
  // seams_from result with no earlier result.
  options.cut.earlier.reset();
  testing::expect_error([&] { (void)run_flatten_job(sphere.polygon_soup(), options); }, "invalid-parameter",
                        "seams_from: result needs the earlier result");
}

}  // namespace
}  // namespace flatcut
