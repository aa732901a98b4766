// Mirror symmetry (mirror_symmetry.h, the `symmetry` parameter) on bodies that are their own mirror
// images across x = 0: the pairing of vertices, edges and faces; a mesh that is not symmetric named
// where it is not; and under every strategy a cut that is its own image and pieces laid out as each
// other's reflections (a pair of halves, a pair of separate bodies, a piece across the plane).
#include "core/cut/mirror_symmetry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analytic_meshes.h"
#include "core/pipeline/flatten_pipeline.h"
#include "expect_error.h"

namespace flatcut {
namespace {

using testing::mirrored_body;

constexpr int rings = 16, sectors = 32;

struct MeshOf {
  IntakeResult intake;
  MeshGraph graph;
};

MeshOf mesh_of(const testing::Soup& soup) {
  MeshOf mesh{build_mesh(soup.polygon_soup()), {}};
  mesh.graph = build_mesh_graph(mesh.intake.mesh);
  return mesh;
}

FlattenJobResult flatten_mirrored(const testing::Soup& soup, CutStrategy strategy, std::vector<GivenSeam> seams = {}) {
  FlattenJobOptions options;
  options.strategy = strategy;
  options.cut.symmetry = SymmetryPlane{{1.0, 0.0, 0.0}, 0.0};
  options.cut.given_seams = std::move(seams);
  return run_flatten_job(soup.polygon_soup(), options);
}

// The largest difference between a pattern edge's length and its mirror image's, over the pattern's
// longest edge: 0 for pieces laid out as each other's reflections.
double mirrored_edge_mismatch(const FlattenJobResult& result) {
  const MeshMirror& mirror = *result.cut.mirror;
  const OpenedMesh& opened = result.cut.opened;
  const std::vector<Vec2>& uv = result.flattening.uv;
  double largest = 0.0, longest = 0.0;
  for (std::uint32_t f = 0; f < opened.faces.size(); ++f) {
    const auto& corners = opened.faces[f];
    const auto& image = opened.faces[mirror.face[f]];
    const auto image_of = [&](std::uint32_t v) {
      return *std::find_if(image.begin(), image.end(), [&](std::uint32_t w) {
        return opened.source_vertex[w] == mirror.vertex[opened.source_vertex[v]];
      });
    };
    for (std::size_t k = 0; k < 3; ++k) {
      const std::uint32_t a = corners[k], b = corners[(k + 1) % 3];
      const double length = distance(uv[a], uv[b]);
      largest = std::max(largest, std::abs(length - distance(uv[image_of(a)], uv[image_of(b)])));
      longest = std::max(longest, length);
    }
  }
  return largest / longest;
}

void expect_symmetric_pattern(const FlattenJobResult& result, const char* what) {
  ASSERT_TRUE(result.cut.mirror) << what;
  const MeshMirror& mirror = *result.cut.mirror;
  EXPECT_TRUE(cut_is_symmetric(result.cut.graph, mirror, result.cut.cut)) << what;
  EXPECT_EQ(result.metrics.flipped_triangles, 0u) << what;
  for (std::size_t p = 0; p < result.cut.opened.pieces.size(); ++p) {
    EXPECT_EQ(result.cut.opened.pieces[p].euler_characteristic, 1) << what << ": piece " << p << " is not a disk";
  }
  EXPECT_LT(mirrored_edge_mismatch(result), 1e-9) << what;
  for (std::uint32_t f = 0; f < result.cut.opened.faces.size(); ++f) {
    const std::uint32_t p = result.cut.opened.piece[f];
    ASSERT_TRUE(result.piece_reports[p].mirror) << what;
    EXPECT_EQ(*result.piece_reports[p].mirror, result.cut.opened.piece[mirror.face[f]]) << what << ": face " << f;
  }
  for (const PieceReport& report : result.piece_reports) EXPECT_EQ(report.mirror_deviation, 0.0) << what;
}

TEST(MirrorMesh, PairsEveryVertexEdgeAndFaceOfAMirroredBody) {
  const MeshOf mesh = mesh_of(mirrored_body(rings, sectors));
  const MeshMirror mirror = mirror_mesh(mesh.intake.mesh, mesh.graph, {{2.0, 0.0, 0.0}, 0.0});
  EXPECT_EQ(mirror.normal, (Vec3{1.0, 0.0, 0.0}));
  std::size_t on_plane = 0;
  for (std::uint32_t v = 0; v < mesh.graph.vertex_count(); ++v) {
    EXPECT_EQ(mirror.vertex[mirror.vertex[v]], v);
    const Vec3 &p = mesh.graph.positions[v], &q = mesh.graph.positions[mirror.vertex[v]];
    EXPECT_NEAR(q[0], -p[0], 1e-12);
    EXPECT_NEAR(q[1], p[1], 1e-12);
    if (mirror.vertex[v] == v) ++on_plane;
  }
  // The poles and the two meridians in the plane.
  EXPECT_EQ(on_plane, static_cast<std::size_t>(2 + 2 * (rings - 1)));
  for (std::uint32_t e = 0; e < mesh.graph.edge_count(); ++e) EXPECT_EQ(mirror.edge[mirror.edge[e]], e);
  for (std::uint32_t f = 0; f < mesh.graph.face_count(); ++f) {
    EXPECT_EQ(mirror.face[mirror.face[f]], f);
    EXPECT_NE(mirror.face[f], f);  // no face lies across the plane of this body
  }
}

TEST(MirrorMesh, RefusesAMeshThatIsNotItsOwnImageNamingAVertex) {
  testing::Soup moved = mirrored_body(rings, sectors);
  moved.vertices[40][1] += 0.02;
  const MeshOf mesh = mesh_of(moved);
  testing::expect_error([&] { (void)mirror_mesh(mesh.intake.mesh, mesh.graph, {{1.0, 0.0, 0.0}, 0.0}); }, "invalid-parameter",
                        "symmetry: the mesh is not its own mirror image across the plane: input vertex ");
  const std::string message = testing::expect_error(
      [&] { (void)mirror_mesh(mesh.intake.mesh, mesh.graph, {{1.0, 0.0, 0.0}, 0.0}); }, "invalid-parameter", "2 of ");
  EXPECT_NE(message.find("input vertex 40 at"), std::string::npos) << message;  // the first of the two, by mesh vertex
  const MeshOf body = mesh_of(mirrored_body(rings, sectors));
  testing::expect_error([&] { (void)mirror_mesh(body.intake.mesh, body.graph, {{0.0, 1.0, 0.0}, 0.0}); }, "invalid-parameter",
                        "no vertex lies at its reflection");
  testing::expect_error([&] { (void)mirror_mesh(body.intake.mesh, body.graph, {{0.0, 0.0, 0.0}, 0.0}); }, "invalid-parameter",
                        "symmetry: the plane's normal has no length");
  // A plane that is not the body's: x = 0.1.
  testing::expect_error([&] { (void)mirror_mesh(body.intake.mesh, body.graph, {{1.0, 0.0, 0.0}, 0.1}); }, "invalid-parameter",
                        "vertices are like it");
}

TEST(MirrorSymmetry, EveryStrategysCutIsItsOwnImageAndItsPiecesAreCongruent) {
  const testing::Soup body = mirrored_body(rings, sectors);
  for (CutStrategy strategy : {CutStrategy::strain, CutStrategy::automatic, CutStrategy::flips, CutStrategy::curvature}) {
    const FlattenJobResult result = flatten_mirrored(body, strategy);
    expect_symmetric_pattern(result, to_string(strategy));
    // The closed body is seeded on the plane: its seed edge is its own image (the edge it grew by has
    // its image in a seam of the same reason).
    const auto seed = std::find_if(result.cut.cut.seams.begin(), result.cut.cut.seams.end(),
                                   [](const Seam& seam) { return seam.reason == SeamReason::closed_seed; });
    ASSERT_NE(seed, result.cut.cut.seams.end()) << to_string(strategy);
    const std::uint32_t edge = result.cut.graph.edge_between(seed->vertices[0], seed->vertices[1]);
    EXPECT_EQ(result.cut.mirror->edge[edge], edge) << to_string(strategy);
  }
  // The strain strategy cuts this body: on one side, and the other side by the images.
  const FlattenJobResult strain = flatten_mirrored(body, CutStrategy::strain);
  EXPECT_GT(strain.strain_cuts, 0u);
  EXPECT_GT(strain.cut.cut.mirror_images, 0u);
}

TEST(MirrorSymmetry, ASeamAlongThePlaneGivesTwoHalvesLaidOutAsEachOthersReflections) {
  const testing::Soup body = mirrored_body(rings, sectors);
  // The meridians in the plane (longitudes 90 and 270 degrees), pole to pole and back.
  GivenSeam meridians;
  const auto vertex = [](int ring, int sector) { return GivenSeamPoint{static_cast<std::uint64_t>(1 + (ring - 1) * sectors + sector), {}}; };
  meridians.push_back({0, {}});
  for (int i = 1; i < rings; ++i) meridians.push_back(vertex(i, sectors / 4));
  meridians.push_back({static_cast<std::uint64_t>(1 + (rings - 1) * sectors), {}});
  for (int i = rings - 1; i >= 1; --i) meridians.push_back(vertex(i, 3 * sectors / 4));
  meridians.push_back({0, {}});
  const FlattenJobResult result = flatten_mirrored(body, CutStrategy::strain, {meridians});
  expect_symmetric_pattern(result, "halves");
  std::size_t paired = 0;
  for (std::uint32_t p = 0; p < result.piece_reports.size(); ++p) {
    const std::uint32_t image = *result.piece_reports[p].mirror;
    if (image == p) continue;
    ++paired;
    EXPECT_EQ(*result.piece_reports[image].mirror, p);
    EXPECT_NEAR(result.piece_reports[p].strain.area, result.piece_reports[image].strain.area, 1e-9);
    EXPECT_NEAR(result.piece_reports[p].strain.at_quantile, result.piece_reports[image].strain.at_quantile, 1e-12);
  }
  EXPECT_EQ(paired, result.piece_reports.size());  // no piece lies across the cut plane
}

TEST(MirrorSymmetry, TwoSeparateBodiesAreCutAsEachOthersImages) {
  // The body moved to x = 3, and its reflection at x = -3 (faces turned to stay outward).
  testing::Soup right = mirrored_body(rings, sectors);
  for (Vec3& p : right.vertices) p[0] += 3.0;
  testing::Soup left = right;
  for (Vec3& p : left.vertices) p[0] = -p[0];
  for (auto& face : left.faces) std::reverse(face.begin(), face.end());
  testing::Soup both = right;
  both.append(left);
  for (CutStrategy strategy : {CutStrategy::strain, CutStrategy::flips}) {
    const FlattenJobResult result = flatten_mirrored(both, strategy);
    expect_symmetric_pattern(result, to_string(strategy));
    for (std::uint32_t p = 0; p < result.piece_reports.size(); ++p) EXPECT_NE(*result.piece_reports[p].mirror, p);
    EXPECT_EQ(std::count_if(result.cut.cut.seams.begin(), result.cut.cut.seams.end(),
                            [](const Seam& s) { return s.reason == SeamReason::closed_seed; }),
              2);  // one seed, and its image
  }
}

}  // namespace
}  // namespace flatcut
