// The whole flatten job on the real meshes: no flipped or crushed triangle in any final pattern, and
// the paper's Fig. 8 claim (cuts lower the distortion) on the cow.
#include "core/pipeline/flatten_pipeline.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "analytic_meshes.h"
#include "core/io/mesh_reader.h"

namespace flatcut {
namespace {

std::filesystem::path test_mesh(const char* name) { return std::filesystem::path(FLATCUT_TEST_DATA) / name; }

class RealMeshFlatten : public ::testing::TestWithParam<const char*> {};

TEST_P(RealMeshFlatten, FinalPatternHasNoFlippedOrCrushedTriangle) {
  const auto path = test_mesh(GetParam());
  const FlattenJobResult result = run_flatten_job(read_mesh_file(path));
  EXPECT_EQ(result.metrics.flipped_triangles, 0u);
  // Every one of these lands well below xatlas's 0.11 on the cow; 0.2 leaves room for the cut to vary.
  EXPECT_LT(result.metrics.area_distortion, 0.2);
  // No triangle crushed to a sliver (relaxations that keep orientation also keep a share of each
  // area): every one of these lands at L2 stretch <= 1.05 and L-infinity <= 35; when only
  // orientation bounded them, the cow reached 4,772 and 1.3 million.
  EXPECT_LT(result.metrics.stretch_l2, 1.1);
  EXPECT_LT(result.metrics.stretch_linf, 100.0);
  EXPECT_LE(result.flip_cuts, static_cast<std::size_t>(FlattenJobOptions{}.max_flip_cuts));
}

// The developer set in tests/data but turbineblade.ply (199k triangles, too long for the suite:
// docs/benchmarks.md has its figures); the open cylinder is analytic (spring_flattening_test).
INSTANTIATE_TEST_SUITE_P(SharedMeshes, RealMeshFlatten,
                         ::testing::Values("cow.obj", "spot.obj", "fertility.off", "camelhead.off", "snail.obj",
                                           "hemisphere.off", "beetle.off", "nefertiti.off", "tshirt.obj",
                                           "teapot.obj", "longsleeve.obj", "Vase.stl"),
                         [](const auto& test_info) {
                           std::string name = test_info.param;
                           std::replace(name.begin(), name.end(), '.', '_');
                           return name;
                         });

TEST(FlattenPipeline, CutsLowerTheCowsDistortion) {
  // Fig. 8 on the cow: the pattern with only the cuts a disk needs (the closed seed) against the
  // pattern with flatcut's cuts.
  const PolygonSoup cow = read_mesh_file(std::string(FLATCUT_TEST_DATA) + "/cow.obj");
  FlattenJobOptions disk_only;
  disk_only.strategy = CutStrategy::flips;
  disk_only.max_flip_cuts = 0;
  const FlattenJobResult uncut = run_flatten_job(cow, disk_only);
  const FlattenJobResult cut = run_flatten_job(cow);
  ASSERT_EQ(uncut.cut.cut.seams.size(), 1u);
  EXPECT_GT(cut.cut.cut.seams.size(), 1u);
  EXPECT_EQ(uncut.metrics.flipped_triangles, 0u);
  EXPECT_EQ(cut.metrics.flipped_triangles, 0u);
  EXPECT_LT(cut.metrics.area_distortion, 0.25 * uncut.metrics.area_distortion);
  EXPECT_LT(cut.metrics.edge_length_distortion, 0.25 * uncut.metrics.edge_length_distortion);
}

TEST(FlattenPipeline, SplitsTheCowWhereItsPatternOverlapsItself) {
  const PolygonSoup cow = read_mesh_file(std::string(FLATCUT_TEST_DATA) + "/cow.obj");
  FlattenJobOptions keep_overlaps;
  keep_overlaps.max_overlap_cuts = 0;
  const FlattenJobResult one_piece = run_flatten_job(cow, keep_overlaps);
  const FlattenJobResult split = run_flatten_job(cow);
  ASSERT_EQ(one_piece.cut.opened.pieces.size(), 1u);
  EXPECT_EQ(one_piece.overlap_cuts, 0u);
  ASSERT_GT(one_piece.metrics.outline_crossings, 0u);
  EXPECT_GE(split.overlap_cuts, 1u);
  EXPECT_EQ(split.cut.opened.pieces.size(), 1 + split.overlap_cuts);  // each split makes one more piece
  EXPECT_LT(split.metrics.outline_crossings, one_piece.metrics.outline_crossings);
  // The area lying over itself falls from 5 % of the pattern to under half a percent (README).
  EXPECT_GT(one_piece.metrics.overlap_share, 0.02);
  EXPECT_LT(split.metrics.overlap_share, 0.2 * one_piece.metrics.overlap_share);
  EXPECT_EQ(split.metrics.flipped_triangles, 0u);
  std::size_t overlap_seams = 0;
  for (const Seam& seam : split.cut.cut.seams) overlap_seams += seam.reason == SeamReason::overlap ? 1 : 0;
  EXPECT_GE(overlap_seams, split.overlap_cuts);
  // No crumbs: every piece keeps at least 32 faces.
  for (const auto& piece : split.cut.opened.pieces) EXPECT_GE(piece.faces, 32u);
  // The halves are relaxed apart, not left as they were cut.
  EXPECT_LE(split.metrics.area_distortion, one_piece.metrics.area_distortion * 1.05);
}

TEST(FlattenPipeline, CurvatureStrategyMakesNoFlipCuts) {
  const PolygonSoup cow = read_mesh_file(std::string(FLATCUT_TEST_DATA) + "/cow.obj");
  FlattenJobOptions options;
  options.strategy = CutStrategy::curvature;
  const FlattenJobResult result = run_flatten_job(cow, options);
  EXPECT_EQ(result.flip_cuts, 0u);
  for (const Seam& seam : result.cut.cut.seams) EXPECT_NE(seam.reason, SeamReason::flip);
  EXPECT_EQ(result.metrics.flipped_triangles, 0u);  // the final pass removes the spring layout's folds
  EXPECT_TRUE(result.injective_pass);
}

// A surface curved evenly: `auto` leaves it to the flip cuts instead of slitting it at nearly every
// vertex, as `curvature` does.
TEST(FlattenPipeline, AutoStrategyDoesNotCutEvenlySpreadCurvature) {
  const PolygonSoup cap = testing::spherical_cap(24).polygon_soup();
  const FlattenJobResult automatic = run_flatten_job(cap);
  EXPECT_TRUE(automatic.cut.cut.curvature_spread);
  EXPECT_EQ(testing::count_seams(automatic.cut.cut, SeamReason::curvature), 0u);
  EXPECT_EQ(automatic.metrics.flipped_triangles, 0u);
  EXPECT_LT(automatic.metrics.area_distortion, 0.05);
  FlattenJobOptions options;
  options.strategy = CutStrategy::curvature;
  const FlattenJobResult slit = run_flatten_job(cap, options);
  EXPECT_FALSE(slit.cut.cut.curvature_spread);
  EXPECT_GT(testing::count_seams(slit.cut.cut, SeamReason::curvature), 100u);
}

// A closed sphere, every vertex a candidate: cut through each, a 5,120-triangle icosphere came out as
// 2,586 seams in 26 pieces; the flip cuts make a few.
TEST(FlattenPipeline, AutoStrategyOpensASphereWithAFewCuts) {
  const FlattenJobResult result = run_flatten_job(testing::icosphere(3).polygon_soup());
  EXPECT_TRUE(result.cut.cut.curvature_spread);
  EXPECT_LT(result.cut.cut.seams.size(), 40u);
  EXPECT_LE(result.cut.opened.pieces.size(), 3u);
  EXPECT_EQ(result.metrics.flipped_triangles, 0u);
  // A sphere opened by a few cuts keeps some distortion (0.18 here in one piece with 4 flip cuts; the
  // flip-cut rounds' pattern moves with the CPU's arithmetic).
  EXPECT_LT(result.metrics.area_distortion, 0.3);
}

TEST(FlattenPipeline, ItsPartsAddUpToTheFlatteningsTime) {
  // The cow goes through every part: flip-cut rounds, the final pass, overlap splits, the layout.
  const FlattenJobResult result = run_flatten_job(read_mesh_file(std::string(FLATCUT_TEST_DATA) + "/cow.obj"));
  ASSERT_TRUE(result.injective_pass);
  ASSERT_GT(result.overlap_cuts, 0u);
  const FlattenTimings& parts = result.flatten_timings;
  for (const double part : {parts.rounds, parts.final_pass, parts.overlap_splits, parts.layout}) EXPECT_GT(part, 0.0);
  EXPECT_NEAR(parts.rounds + parts.final_pass + parts.overlap_splits + parts.layout, result.flatten_ms, 1e-9 * result.flatten_ms);
  EXPECT_GE(result.cut.timings.total, result.flatten_ms);
}

TEST(FlattenPipeline, ReportsItsStagesAndStopsWhenAsked) {
  const PolygonSoup cow = read_mesh_file(std::string(FLATCUT_TEST_DATA) + "/cow.obj");
  std::vector<std::string> stages;
  std::vector<double> fractions;
  JobControl control;
  control.on_progress = [&](std::string_view stage, double fraction) {
    stages.emplace_back(stage);
    fractions.push_back(fraction);
  };
  FlattenJobOptions options;
  options.control = &control;
  run_flatten_job(cow, options);
  ASSERT_GE(stages.size(), 3u);
  EXPECT_EQ(stages.front(), "cut");
  EXPECT_EQ(stages.back(), "layout");
  EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
  // Asked to stop after the first flattening round: it stops at the next checkpoint.
  int checkpoints = 0;
  control.on_progress = nullptr;
  control.stop_requested = [&checkpoints] { return ++checkpoints > 2; };
  EXPECT_THROW(run_flatten_job(cow, options), JobStopped);
  EXPECT_EQ(checkpoints, 3);
}

}  // namespace
}  // namespace flatcut
