// The whole cut stage on the real meshes: every one, defective ones included after the intake's
// repairs, is cut into disks with every candidate on a seam.
#include "core/pipeline/cut_pipeline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "analytic_meshes.h"
#include "core/io/mesh_reader.h"
#include "core/mesh/vector_math.h"

namespace flatcut {
namespace {

class RealMeshCut : public ::testing::TestWithParam<const char*> {};

TEST_P(RealMeshCut, EveryPieceIsADiskThroughEveryCandidate) {
  const auto path = std::filesystem::path(FLATCUT_TEST_DATA) / GetParam();
  const CutJobResult result = run_cut_job(read_mesh_file(path));
  EXPECT_EQ(result.opened.pieces.size(), result.intake.mesh.components.size());
  testing::expect_disks_through_candidates(result);
  EXPECT_EQ(result.cut.descent_fallbacks, 0u);  // the adaptive map is exact: descent never stalls
}

INSTANTIATE_TEST_SUITE_P(SharedMeshes, RealMeshCut,
                         ::testing::Values("cow.obj", "spot.obj", "fertility.off", "cube.obj", "camelhead.off", "snail.obj",
                                           "hemisphere.off", "beetle.off", "nefertiti.off", "tshirt.obj",
                                           "turbineblade.ply", "teapot.obj", "longsleeve.obj", "Vase.stl"),
                         [](const auto& test_info) {
                           std::string name = test_info.param;
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

TEST(CutPipeline, FertilityHasEightHandleCuts) {
  const CutJobResult result = run_cut_job(read_mesh_file(std::filesystem::path(FLATCUT_TEST_DATA) / "fertility.off"));
  EXPECT_EQ(testing::count_seams(result.cut, SeamReason::handle), 8u);
}

TEST(CutPipeline, TheCowsCutIsItsClosedSeedThroughTheSharpestVertex) {
  const CutJobResult result = run_cut_job(read_mesh_file(std::string(FLATCUT_TEST_DATA) + "/cow.obj"));
  EXPECT_EQ(testing::count_seams(result.cut, SeamReason::closed_seed), 1u);
  EXPECT_EQ(result.opened.pieces.size(), 1u);
  // Section 4.4: the seed is the shortest edge at the vertex of largest curvature.
  const auto sharpest = static_cast<std::uint32_t>(std::max_element(result.kappa.begin(), result.kappa.end()) - result.kappa.begin());
  const Seam& seed = result.cut.seams.front();
  ASSERT_EQ(seed.reason, SeamReason::closed_seed);
  EXPECT_EQ(seed.vertex, sharpest);
  EXPECT_EQ(seed.kappa, result.kappa[sharpest]);
  ASSERT_GE(seed.vertices.size(), 2u);  // the seed edge, which later steps may extend
  EXPECT_EQ(seed.vertices[0], sharpest);
  double shortest = INFINITY;
  for (const std::uint32_t w : result.graph.neighbours(sharpest)) {
    shortest = std::min(shortest, distance(result.graph.positions[sharpest], result.graph.positions[w]));
  }
  EXPECT_EQ(distance(result.graph.positions[sharpest], result.graph.positions[seed.vertices[1]]), shortest);
  EXPECT_GT(result.timings.total, 0.0);
}

}  // namespace
}  // namespace flatcut
