// The whole flatten job on the real meshes: no flipped triangle in any final pattern and each mesh's
// measured quality kept, and the paper's Fig. 8 claim (cuts lower the distortion) on the cow.
#include "core/pipeline/flatten_pipeline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "analytic_meshes.h"
#include "core/io/mesh_reader.h"

namespace flatcut {
namespace {

std::filesystem::path test_mesh(const char* name) { return std::filesystem::path(FLATCUT_TEST_DATA) / name; }

// What each strategy's job gave on every mesh of the developer set (tests/data) but turbineblade.ply
// (199k triangles, too long for the suite: docs/benchmarks.md has its figures), Release, the 2-core
// development VM: `auto` measured 2026-12-18 at commit 3d9d615, the default `strain` 2026-12-18 as it
// was added. The bounds: 1.5x the area distortion and 2x the stretch's excess over an isometry
// (L2 - 1), so that a regression of half again fails while the rounds' drift with the build's
// arithmetic (Release against ASan) does not; 3x the largest one-face stretch (L-infinity), which
// moves most when a cut lands one edge over. The cube's corners, where three right angles meet, cannot
// flatten under `auto` without a large area error (0.32); `strain` cuts it into an unfolded net.
struct Measured {
  const char* mesh;
  double area_distortion, stretch_l2, stretch_linf;
};
constexpr Measured strain_developer_set[] = {
    {"cow.obj", 0.0558, 1.0562, 35.48},       {"spot.obj", 0.0490, 1.0292, 10.93},   {"fertility.off", 0.0253, 1.0115, 12.04},
    {"camelhead.off", 0.0268, 1.0076, 12.48}, {"snail.obj", 0.0091, 1.0011, 1.06},   {"hemisphere.off", 0.0080, 1.0005, 1.03},
    {"beetle.off", 0.0121, 1.0022, 11.79},    {"nefertiti.off", 0.0102, 1.0004, 1.17}, {"tshirt.obj", 0.0053, 1.0001, 1.39},
    {"teapot.obj", 0.0187, 1.0021, 10.23},    {"longsleeve.obj", 0.0170, 1.0029, 10.41}, {"Vase.stl", 0.0402, 1.0181, 11.00},
    {"cube.obj", 0.0010, 1.0000, 1.00},
};
constexpr Measured auto_developer_set[] = {
    {"cow.obj", 0.0572, 1.0443, 14.57},       {"spot.obj", 0.0566, 1.0299, 11.13},   {"fertility.off", 0.0323, 1.0084, 4.14},
    {"camelhead.off", 0.0344, 1.0146, 53.77}, {"snail.obj", 0.0660, 1.0228, 1.30},   {"hemisphere.off", 0.0388, 1.0045, 1.11},
    {"beetle.off", 0.0144, 1.0041, 11.27},    {"nefertiti.off", 0.0182, 1.0034, 1.54}, {"tshirt.obj", 0.0080, 1.0008, 1.43},
    {"teapot.obj", 0.0524, 1.0085, 10.44},    {"longsleeve.obj", 0.0253, 1.0029, 9.87}, {"Vase.stl", 0.0598, 1.0196, 22.28},
    {"cube.obj", 0.3187, 3.7665, 12.47},
};

void expect_measured_quality(const FlattenJobResult& result, const Measured& measured) {
  EXPECT_EQ(result.metrics.flipped_triangles, 0u);
  EXPECT_LT(result.metrics.area_distortion, 1.5 * measured.area_distortion);
  EXPECT_LT(result.metrics.stretch_l2, 1.0 + 2.0 * std::max(measured.stretch_l2 - 1.0, 0.001));
  EXPECT_LT(result.metrics.stretch_linf, 3.0 * measured.stretch_linf);
}

std::string test_name(const ::testing::TestParamInfo<Measured>& info) {
  std::string name = info.param.mesh;
  std::replace(name.begin(), name.end(), '.', '_');
  return name;
}

class RealMeshFlatten : public ::testing::TestWithParam<Measured> {};

TEST_P(RealMeshFlatten, FinalPatternHasNoFlippedTriangleAndKeepsItsMeasuredQuality) {
  const FlattenJobResult result = run_flatten_job(read_mesh_file(test_mesh(GetParam().mesh)));
  expect_measured_quality(result, GetParam());
  EXPECT_LE(result.strain_cuts, static_cast<std::size_t>(FlattenJobOptions{}.max_cuts));
  EXPECT_EQ(result.flip_cuts, 0u);
  // No split leaves a crumb: every piece cut from a connected piece of the input keeps at least a
  // hundredth of the surface (the developer set's meshes are one piece each, but longsleeve's parts
  // that its non-manifold edges detach, which the intake reports).
  if (result.cut.graph.component_count() == 1) {
    double area = 0.0;
    for (const PieceReport& piece : result.piece_reports) area += piece.strain.area;
    for (const PieceReport& piece : result.piece_reports) EXPECT_GE(piece.strain.area, 0.0099 * area);
  }
  ASSERT_EQ(result.piece_reports.size(), result.cut.opened.pieces.size());
  // The verdict is the piece reports' and the metrics' in one word.
  const bool all_converged = std::all_of(result.piece_reports.begin(), result.piece_reports.end(),
                                         [](const PieceReport& r) { return r.status == PieceStatus::converged; });
  EXPECT_EQ(result.verdict.good, all_converged && result.metrics.area_distortion <= 1.0);
}

INSTANTIATE_TEST_SUITE_P(DeveloperSet, RealMeshFlatten, ::testing::ValuesIn(strain_developer_set), test_name);

class RealMeshFlattenAuto : public ::testing::TestWithParam<Measured> {};

TEST_P(RealMeshFlattenAuto, FinalPatternHasNoFlippedTriangleAndKeepsItsMeasuredQuality) {
  FlattenJobOptions options;
  options.strategy = CutStrategy::automatic;
  const FlattenJobResult result = run_flatten_job(read_mesh_file(test_mesh(GetParam().mesh)), options);
  expect_measured_quality(result, GetParam());
  EXPECT_LE(result.flip_cuts, static_cast<std::size_t>(options.max_flip_cuts));
  EXPECT_EQ(result.strain_cuts, 0u);
}

INSTANTIATE_TEST_SUITE_P(DeveloperSet, RealMeshFlattenAuto, ::testing::ValuesIn(auto_developer_set), test_name);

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
  FlattenJobOptions options;
  options.strategy = CutStrategy::automatic;
  FlattenJobOptions keep_overlaps = options;
  keep_overlaps.max_overlap_cuts = 0;
  const FlattenJobResult one_piece = run_flatten_job(cow, keep_overlaps);
  const FlattenJobResult split = run_flatten_job(cow, options);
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

// min_piece_share (issue 23): no split leaves a part under that share of the surface; with 0 the
// paper's strategy splits the cow down to crumbs of a fraction of a per cent, which it otherwise keeps
// overlapped.
TEST(FlattenPipeline, SplitsLeaveNoPieceUnderTheLeastShare) {
  const PolygonSoup cow = read_mesh_file(std::string(FLATCUT_TEST_DATA) + "/cow.obj");
  FlattenJobOptions options;
  options.strategy = CutStrategy::automatic;
  FlattenJobOptions crumbs = options;
  crumbs.min_piece_share = 0.0;
  const auto smallest_share = [](const FlattenJobResult& result) {
    double total = 0.0, smallest = INFINITY;
    for (const PieceReport& piece : result.piece_reports) total += piece.strain.area, smallest = std::min(smallest, piece.strain.area);
    return smallest / total;
  };
  const FlattenJobResult kept = run_flatten_job(cow, options), split = run_flatten_job(cow, crumbs);
  EXPECT_LT(smallest_share(split), 0.01);
  EXPECT_GE(smallest_share(kept), 0.01);
  EXPECT_LT(kept.overlap_cuts, split.overlap_cuts);
  FlattenJobOptions half = options;
  half.min_piece_share = 0.2;
  EXPECT_GE(smallest_share(run_flatten_job(cow, half)), 0.2);
}

// overlap_free (issue 23): the t-shirt's pieces whose outlines cross themselves by default are laid out
// anew with the scaffold, and none crosses itself; for a little more distortion than the overlapping
// layouts had, and in fewer pieces (the split pass finds nothing to split).
TEST(FlattenPipeline, OverlapFreePiecesLieFlatWithoutCrossingThemselves) {
  const PolygonSoup tshirt = read_mesh_file(test_mesh("tshirt.obj"));
  const FlattenJobResult overlapping = run_flatten_job(tshirt);
  FlattenJobOptions options;
  options.overlap_free = true;
  const FlattenJobResult overlap_free = run_flatten_job(tshirt, options);
  ASSERT_GT(overlapping.metrics.outline_crossings, 0u);
  EXPECT_EQ(overlap_free.metrics.outline_crossings, 0u);
  EXPECT_EQ(overlap_free.metrics.overlap_share, 0.0);
  EXPECT_EQ(overlap_free.metrics.flipped_triangles, 0u);
  EXPECT_LE(overlap_free.cut.opened.pieces.size(), overlapping.cut.opened.pieces.size());
  EXPECT_LT(overlap_free.metrics.area_distortion, 2 * overlapping.metrics.area_distortion);
  EXPECT_LT(overlap_free.metrics.area_distortion, 0.015);
  // Pieces that crossed themselves were laid out anew: no piece is left with a crossing to split.
  EXPECT_LE(overlap_free.overlap_cuts, overlapping.overlap_cuts);
}

// The relative difference of each seam's two sides (seams on the surface's boundary left out), sorted.
std::vector<double> seam_side_differences(const FlattenJobResult& result) {
  std::vector<double> differences;
  for (const SeamSides& sides : result.metrics.seam_sides) {
    if (sides.left > 0 && sides.right > 0) differences.push_back(sides.difference / std::max(sides.left, sides.right));
  }
  std::sort(differences.begin(), differences.end());
  return differences;
}

// Each seam's two sides come out equal (equal_seam_sides, the default): on the t-shirt nine in ten
// within half a per cent (the median 0.05 %), for a sixth more area distortion; the worst, 2 %, is a
// seam of a piece that equal sides would push past the strain bound it met, which keeps its layout.
// Without, springs of equal weight leave sides up to 15 % apart.
TEST(FlattenPipeline, EachSeamsSidesComeOutEqual) {
  const PolygonSoup tshirt = read_mesh_file(test_mesh("tshirt.obj"));
  FlattenJobOptions options;
  const FlattenJobResult equalised = run_flatten_job(tshirt, options);
  const std::vector<double> even = seam_side_differences(equalised);
  ASSERT_FALSE(even.empty());
  EXPECT_LT(even[even.size() / 2], 0.002);
  EXPECT_LT(even[even.size() * 9 / 10], 0.005);
  EXPECT_LT(even.back(), 0.03);
  for (const PieceReport& piece : equalised.piece_reports) EXPECT_NE(piece.why, "the final relaxation moved the piece past the bound");
  EXPECT_EQ(equalised.metrics.flipped_triangles, 0u);
  EXPECT_LT(equalised.metrics.area_distortion, 0.01);
  options.equal_seam_sides = false;
  const FlattenJobResult apart = run_flatten_job(tshirt, options);
  const std::vector<double> alike = seam_side_differences(apart);
  ASSERT_FALSE(alike.empty());
  EXPECT_GT(alike.back(), 0.05);
  for (const SeamSides& sides : apart.metrics.seam_sides) {
    if (sides.right > 0.0 && sides.difference > 0.005 * std::max(sides.left, sides.right)) {
      EXPECT_EQ(sides.why, "equal_seam_sides is off");
    }
  }
}

// A seam whose sides stay more than half a per cent apart says why (issue 23): on the cow, whose
// pieces lie far past the bound, many keep their layouts, each named with its reason.
TEST(FlattenPipeline, SeamsWhoseSidesStayApartSayWhy) {
  const FlattenJobResult cow = run_flatten_job(read_mesh_file(test_mesh("cow.obj")));
  std::size_t apart = 0, named_piece = 0;
  for (const SeamSides& sides : cow.metrics.seam_sides) {
    const bool sewable = !(sides.right > 0.0) || sides.difference <= 0.005 * std::max(sides.left, sides.right);
    EXPECT_EQ(sides.why.empty(), sewable) << sides.left << " against " << sides.right << ": " << sides.why;
    apart += sewable ? 0 : 1;
    named_piece += sides.why.starts_with("piece ") && sides.why.find("keeps its layout: equal sides would") != std::string::npos;
  }
  EXPECT_GT(apart, 0u);
  EXPECT_GT(named_piece, 0u);
}

// Stiff outline springs (seam_stiffness) keep every outline edge near its 3D length, so each seam's two
// sides come out nearly equal too: on the t-shirt within 1 % (median 0.05 %), at more distortion.
TEST(FlattenPipeline, StiffOutlineSpringsMakeEachSeamsSidesEqual) {
  const PolygonSoup tshirt = read_mesh_file(test_mesh("tshirt.obj"));
  FlattenJobOptions options;
  options.equal_seam_sides = false;
  const std::vector<double> alike = seam_side_differences(run_flatten_job(tshirt, options));
  options.flattening.outline_weight = 100;
  const FlattenJobResult stiff = run_flatten_job(tshirt, options);
  const std::vector<double> equal = seam_side_differences(stiff);
  ASSERT_FALSE(alike.empty());
  ASSERT_FALSE(equal.empty());
  EXPECT_GT(alike.back(), 0.05);
  EXPECT_LT(equal.back(), 0.01);
  EXPECT_LT(equal[equal.size() / 2], 0.002);
  EXPECT_EQ(stiff.metrics.flipped_triangles, 0u);
  EXPECT_LT(stiff.metrics.area_distortion, 0.01);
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
  FlattenJobOptions auto_options;
  auto_options.strategy = CutStrategy::automatic;
  const FlattenJobResult automatic = run_flatten_job(cap, auto_options);
  EXPECT_TRUE(automatic.cut.cut.curvature_spread);
  EXPECT_EQ(testing::count_seams(automatic.cut.cut, SeamReason::curvature), 0u);
  EXPECT_EQ(automatic.metrics.flipped_triangles, 0u);
  EXPECT_LT(automatic.metrics.area_distortion, 0.05);  // 0.033 measured
  FlattenJobOptions options;
  options.strategy = CutStrategy::curvature;
  const FlattenJobResult slit = run_flatten_job(cap, options);
  EXPECT_FALSE(slit.cut.cut.curvature_spread);
  EXPECT_GT(testing::count_seams(slit.cut.cut, SeamReason::curvature), 100u);
}

// A closed sphere, every vertex a candidate: cut through each, a 5,120-triangle icosphere came out as
// 2,586 seams in 26 pieces; the flip cuts make a few.
TEST(FlattenPipeline, AutoStrategyOpensASphereWithAFewCuts) {
  FlattenJobOptions options;
  options.strategy = CutStrategy::automatic;
  const FlattenJobResult result = run_flatten_job(testing::icosphere(3).polygon_soup(), options);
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
  for (const double part : {parts.rounds, parts.final_pass, parts.overlap_splits, parts.seam_sides, parts.layout}) EXPECT_GT(part, 0.0);
  EXPECT_NEAR(parts.rounds + parts.final_pass + parts.overlap_splits + parts.seam_sides + parts.layout, result.flatten_ms,
              1e-9 * result.flatten_ms);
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

// The strain strategy against its bound (max_strain at strain_quantile of each piece's area).
bool every_piece_converged(const FlattenJobResult& result) {
  return std::all_of(result.piece_reports.begin(), result.piece_reports.end(),
                     [](const PieceReport& r) { return r.status == PieceStatus::converged; });
}

// The hemisphere flattened whole reaches strain 0.33 on 99 % of its area (its rim shrinks round its
// circumference): under a looser bound it gets no cut, under 5 % cuts that meet it, under 2 % the
// rounds run out before they meet it and the result says so.
TEST(StrainStrategy, CutsTheHemisphereOnlyAsTheBoundAsks) {
  const PolygonSoup hemisphere = read_mesh_file(test_mesh("hemisphere.off"));
  FlattenJobOptions loose;
  loose.max_strain = 0.35;
  const FlattenJobResult whole = run_flatten_job(hemisphere, loose);
  EXPECT_EQ(whole.strain_cuts, 0u);
  EXPECT_EQ(whole.cut.opened.pieces.size(), 1u);
  EXPECT_TRUE(every_piece_converged(whole));
  EXPECT_TRUE(whole.verdict.good);

  const FlattenJobResult cut = run_flatten_job(hemisphere);
  EXPECT_GT(cut.strain_cuts, 0u);
  EXPECT_LE(cut.strain_rounds, FlattenJobOptions{}.max_strain_rounds);
  EXPECT_EQ(cut.metrics.flipped_triangles, 0u);
  EXPECT_TRUE(every_piece_converged(cut));
  for (const PieceReport& piece : cut.piece_reports) EXPECT_LE(piece.strain.at_quantile, 0.05);
  EXPECT_TRUE(cut.verdict.good);
  EXPECT_LT(cut.metrics.area_distortion, 0.25 * whole.metrics.area_distortion);

  FlattenJobOptions tight;
  tight.max_strain = 0.02;
  const FlattenJobResult tighter = run_flatten_job(hemisphere, tight);
  EXPECT_GT(tighter.strain_cuts, cut.strain_cuts);
  for (const PieceReport& piece : tighter.piece_reports) {
    if (piece.strain.at_quantile > 0.02) {
      EXPECT_NE(piece.status, PieceStatus::converged);
      EXPECT_FALSE(piece.why.empty());
    }
  }
  EXPECT_EQ(tighter.verdict.good, every_piece_converged(tighter));
}

// A developable surface flattens within any bound with the cuts that make it a disk alone.
// A woven fabric's bounds (issue 24): with the grain along y, 5 % along it and 20 % across, the
// hemisphere meets them with fewer cuts than 5 % every way takes, its warp strain under 5 % on 99 % of
// every piece's area while its weft goes past 5 % somewhere.
TEST(StrainStrategy, AFabricsWarpBoundHoldsWhileItsWeftTakesMore) {
  const PolygonSoup hemisphere = read_mesh_file(test_mesh("hemisphere.off"));
  const FlattenJobResult isotropic = run_flatten_job(hemisphere, {});
  FlattenJobOptions options;
  options.fabric = FabricBound{0.05, 0.2};
  options.grain = {{std::nullopt, {0.0, 1.0, 0.0}}};
  const FlattenJobResult woven = run_flatten_job(hemisphere, options);
  EXPECT_LT(woven.strain_cuts, isotropic.strain_cuts);
  double widest_weft = 0.0;
  for (const PieceReport& piece : woven.piece_reports) {
    ASSERT_TRUE(piece.fabric);
    EXPECT_EQ(piece.status, PieceStatus::converged) << piece.why;
    EXPECT_LE(piece.fabric->first.at_quantile, 0.05);
    EXPECT_LE(piece.fabric->second.at_quantile, 0.2);
    widest_weft = std::max(widest_weft, piece.fabric->second.largest);
  }
  EXPECT_GT(widest_weft, 0.05);
  EXPECT_EQ(woven.metrics.flipped_triangles, 0u);
}

TEST(StrainStrategy, LeavesADevelopableSurfaceUncut) {
  const FlattenJobResult result = run_flatten_job(testing::open_cylinder(8, 24, 0.5, 1.0).polygon_soup());
  EXPECT_EQ(result.strain_cuts, 0u);
  EXPECT_EQ(result.strain_rounds, 1);
  ASSERT_EQ(result.piece_reports.size(), 1u);
  EXPECT_LT(result.piece_reports[0].strain.largest, 0.05);
  EXPECT_TRUE(result.verdict.good);
}

// With no cut allowed, the cow stays over the bound, and the result says why, piece by piece and in
// its verdict.
TEST(StrainStrategy, ReportsABoundItCouldNotMeet) {
  FlattenJobOptions options;
  options.max_cuts = 0;
  options.max_overlap_cuts = 0;
  const FlattenJobResult result = run_flatten_job(read_mesh_file(test_mesh("cow.obj")), options);
  EXPECT_EQ(result.strain_cuts, 0u);
  ASSERT_EQ(result.piece_reports.size(), 1u);
  EXPECT_GT(result.piece_reports[0].strain.at_quantile, 0.05);
  EXPECT_GT(result.piece_reports[0].strain.share_over_bound, 0.0);
  EXPECT_EQ(result.piece_reports[0].status, PieceStatus::bound_not_met);
  EXPECT_NE(result.piece_reports[0].why.find("max_cuts"), std::string::npos);
  EXPECT_FALSE(result.verdict.good);
  ASSERT_FALSE(result.verdict.problems.empty());
  EXPECT_NE(result.verdict.problems.back().find("strain bound"), std::string::npos);
}

// A vented CAD part: a closed plate of genus 24 (a 6 x 4 grid of square holes). Every handle needs a
// cut; the pattern keeps its area within a tenth (0.05-0.06 measured), with fewer pieces than `auto`
// makes of it.
TEST(StrainStrategy, FlattensAPlateOfGenus24) {
  const PolygonSoup plate = testing::perforated_plate(6, 4, 2).polygon_soup();
  const FlattenJobResult result = run_flatten_job(plate);
  ASSERT_EQ(result.cut.graph.component_genus[0], 24);
  EXPECT_EQ(testing::count_seams(result.cut.cut, SeamReason::handle), 48u);
  EXPECT_EQ(result.metrics.flipped_triangles, 0u);
  EXPECT_LT(result.metrics.area_distortion, 0.1);
  for (const ComponentInfo& piece : result.cut.opened.pieces) {
    EXPECT_EQ(piece.euler_characteristic, 1);
    EXPECT_EQ(piece.boundary_loops, 1u);
  }
  FlattenJobOptions paper;
  paper.strategy = CutStrategy::automatic;
  EXPECT_LT(result.cut.opened.pieces.size(), run_flatten_job(plate, paper).cut.opened.pieces.size());
}

}  // namespace
}  // namespace flatcut
