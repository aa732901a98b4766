#include "core/flatten/spring_flattening.h"

#include <gtest/gtest.h>

#include "analytic_meshes.h"
#include "core/pipeline/flatten_pipeline.h"

namespace flatcut {
namespace {

FlattenJobResult flatten(const testing::Soup& soup, CutStrategy strategy = CutStrategy::automatic) {
  FlattenJobOptions options;
  options.strategy = strategy;
  return run_flatten_job(soup.polygon_soup(), options);
}

// A 16 x 16 height field, 2 units across, with a Gaussian bump in the middle: curved everywhere.
testing::Soup gaussian_bump() {
  return testing::height_field(16, 2.0, [](double x, double y) {
    return 0.5 * std::exp(-((x - 1) * (x - 1) + (y - 1) * (y - 1)));
  });
}

TEST(SpringFlattening, OpenCylinderCutAlongAGeneratorFlattensIsometrically) {
  const FlattenJobResult result = flatten(testing::open_cylinder(8, 24, 1.0, 3.0));
  ASSERT_EQ(result.cut.opened.pieces.size(), 1u);
  // An isometry exists, and the relaxation reaches it to rounding (~1e-15 measured; docs/method.md).
  EXPECT_LT(result.metrics.edge_length_distortion, 1e-12);
  EXPECT_LT(result.metrics.area_distortion, 1e-12);
  EXPECT_EQ(result.metrics.flipped_triangles, 0u);
}

TEST(SpringFlattening, ConeCutFromItsApexFlattensIsometrically) {
  const FlattenJobResult result = flatten(testing::cone(8, 24, 1.0, 1.2));
  ASSERT_EQ(result.cut.cut.seams.size(), 1u);
  EXPECT_LT(result.metrics.edge_length_distortion, 1e-12);
  EXPECT_LT(result.metrics.area_distortion, 1e-12);
  EXPECT_EQ(result.metrics.flipped_triangles, 0u);
}

TEST(SpringFlattening, FlatPatchStaysCongruent) {
  const testing::Soup patch = testing::height_field(12, 2.0, [](double, double) { return 0.0; });
  const FlattenJobResult result = flatten(patch);
  EXPECT_TRUE(result.cut.cut.seams.empty());
  // Congruent: every pair of vertices keeps its distance, not just the edges.
  const auto& uv = result.flattening.uv;
  const auto& p = result.positions;
  for (std::size_t a = 0; a < uv.size(); a += 7) {
    for (std::size_t b = a + 1; b < uv.size(); b += 11) {
      const double d3 = std::hypot(p[a][0] - p[b][0], p[a][1] - p[b][1], p[a][2] - p[b][2]);
      const double d2 = std::hypot(uv[a][0] - uv[b][0], uv[a][1] - uv[b][1]);
      EXPECT_NEAR(d2, d3, 1e-9 * (1 + d3));
    }
  }
}

TEST(SpringFlattening, RelaxationLowersTheEnergyOfACurvedPatch) {
  const FlattenJobResult result = flatten(gaussian_bump(), CutStrategy::curvature);
  ASSERT_EQ(result.flattening.pieces.size(), 1u);
  const PieceFlattening& piece = result.flattening.pieces[0];
  EXPECT_LT(piece.final_energy, piece.initial_energy);
  EXPECT_TRUE(piece.converged);
  EXPECT_EQ(result.metrics.flipped_triangles, 0u);
}

// Each piece says why its last relaxation stopped: by the tolerance, or with its steps run out.
TEST(SpringFlattening, EachPieceReportsWhyItsRelaxationStopped) {
  const FlattenJobResult converged = flatten(gaussian_bump(), CutStrategy::curvature);
  EXPECT_EQ(converged.flattening.pieces[0].status, RelaxationStatus::converged);
  EXPECT_EQ(converged.flattening.pieces[0].solver_failures, 0);
  FlattenJobOptions options;
  options.strategy = CutStrategy::curvature;
  options.flattening.max_iterations = 1;
  options.flattening.unfold_iterations = 0;
  options.equal_seam_sides = false;  // whose steps would count on
  const FlattenJobResult capped = run_flatten_job(gaussian_bump().polygon_soup(), options);
  const PieceFlattening& piece = capped.flattening.pieces[0];
  EXPECT_FALSE(piece.converged);
  EXPECT_EQ(piece.status, RelaxationStatus::iteration_cap);
  EXPECT_EQ(piece.iterations, 1);
  EXPECT_STREQ(to_string(piece.status), "iteration-cap");
}

// Large pieces are relaxed by L-BFGS preconditioned with the unfolding's cotangent Laplacian instead of
// local-global steps; with the threshold lowered, the bump's piece takes that path and must reach the
// same minimum of eq. 4.
TEST(SpringFlattening, PreconditionedRelaxationReachesTheLocalGlobalMinimum) {
  const testing::Soup bump = gaussian_bump();
  FlattenJobOptions options;
  options.strategy = CutStrategy::curvature;
  const FlattenJobResult local_global = run_flatten_job(bump.polygon_soup(), options);
  options.flattening.preconditioned_from = 3;
  const FlattenJobResult preconditioned = run_flatten_job(bump.polygon_soup(), options);
  ASSERT_EQ(preconditioned.flattening.pieces.size(), 1u);
  const PieceFlattening& piece = preconditioned.flattening.pieces[0];
  const PieceFlattening& reference = local_global.flattening.pieces[0];
  EXPECT_TRUE(piece.converged);
  EXPECT_LT(piece.final_energy, piece.initial_energy);
  EXPECT_NEAR(piece.final_energy, reference.final_energy, 1e-4 * reference.final_energy);
  EXPECT_NEAR(preconditioned.metrics.area_distortion, local_global.metrics.area_distortion, 1e-3);
  EXPECT_EQ(preconditioned.metrics.flipped_triangles, 0u);
  // Not the same computation: the two paths' layouts differ in more than their last bits.
  EXPECT_NE(preconditioned.flattening.uv, local_global.flattening.uv);
}

// On that path the unfolding stops after preconditioned_unfold_iterations of its steps (10 of the 30 a
// small piece takes): the L-BFGS steps after them reach the same minimum.
TEST(SpringFlattening, PreconditionedPathNeedsFewerUnfoldingSteps) {
  const testing::Soup bump = gaussian_bump();
  FlattenJobOptions options;
  options.strategy = CutStrategy::curvature;
  options.flattening.preconditioned_from = 3;
  const FlattenJobResult capped = run_flatten_job(bump.polygon_soup(), options);
  options.flattening.preconditioned_unfold_iterations = options.flattening.unfold_iterations;
  const FlattenJobResult all_steps = run_flatten_job(bump.polygon_soup(), options);
  ASSERT_EQ(capped.flattening.pieces.size(), 1u);
  const PieceFlattening& piece = capped.flattening.pieces[0];
  const PieceFlattening& reference = all_steps.flattening.pieces[0];
  EXPECT_TRUE(piece.converged);
  EXPECT_NEAR(piece.final_energy, reference.final_energy, 1e-4 * reference.final_energy);
  EXPECT_EQ(capped.metrics.flipped_triangles, 0u);
  EXPECT_NE(capped.flattening.uv, all_steps.flattening.uv);  // the cap took effect
}

TEST(SpringFlattening, RelaxingFurtherLowersTheEnergyAndFlipsNothing) {
  const testing::Soup bump = gaussian_bump();
  FlattenJobOptions options;
  options.strategy = CutStrategy::curvature;
  options.flattening.max_iterations = 2;  // stopped well before convergence
  FlattenJobResult result = run_flatten_job(bump.polygon_soup(), options);
  ASSERT_EQ(result.flattening.pieces.size(), 1u);
  const PieceFlattening stopped = result.flattening.pieces[0];
  ASSERT_FALSE(stopped.converged);
  options.flattening.max_iterations = 100;
  relax_further(result.cut.opened, result.positions, result.flattening, options.flattening);
  const PieceFlattening& relaxed = result.flattening.pieces[0];
  EXPECT_LT(relaxed.final_energy, stopped.final_energy);
  EXPECT_EQ(relaxed.initial_energy, stopped.initial_energy);
  EXPECT_GT(relaxed.iterations, stopped.iterations);
  EXPECT_TRUE(relaxed.converged);
  const PatternMetrics metrics = measure_pattern(result.cut.graph, result.cut.cut, result.cut.opened, result.positions,
                                                 result.flattening.uv);
  EXPECT_EQ(metrics.flipped_triangles, 0u);
  // A converged piece is left as it is.
  const std::vector<Vec2> before = result.flattening.uv;
  relax_further(result.cut.opened, result.positions, result.flattening, options.flattening);
  EXPECT_EQ(result.flattening.uv, before);
  EXPECT_EQ(result.flattening.pieces[0].iterations, relaxed.iterations);
}

TEST(SpringFlattening, RelaxingFurtherLeavesFlippedPiecesToTheFinalPassWhenAsked) {
  const testing::Soup bump = testing::height_field(8, 2.0, [](double x, double y) { return 0.3 * x * y; });
  FlattenJobOptions options;
  options.strategy = CutStrategy::curvature;
  options.flattening.max_iterations = 1;
  FlattenJobResult result = run_flatten_job(bump.polygon_soup(), options);
  ASSERT_FALSE(result.flattening.pieces[0].converged);
  for (Vec2& q : result.flattening.uv) q[1] = -q[1];  // mirrored: every triangle flipped
  const std::vector<Vec2> mirrored = result.flattening.uv;
  options.flattening.max_iterations = 100;
  relax_further(result.cut.opened, result.positions, result.flattening, options.flattening, false);
  EXPECT_EQ(result.flattening.uv, mirrored);
  relax_further(result.cut.opened, result.positions, result.flattening, options.flattening, true);
  EXPECT_NE(result.flattening.uv, mirrored);
}

std::size_t flipped_triangles(const FlattenJobResult& job) {
  return measure_pattern(job.cut.graph, job.cut.cut, job.cut.opened, job.positions, job.flattening.uv).flipped_triangles;
}

// A large piece relaxed further from a layout, not unfolded first, gets the cotangent Laplacian
// factorised for it as the preconditioner: with the threshold lowered, the bump's piece takes that path
// and reaches the local-global steps' minimum.
TEST(SpringFlattening, RelaxingALargePieceFurtherIsPreconditionedToTheSameMinimum) {
  const testing::Soup bump = gaussian_bump();
  FlattenJobOptions options;
  options.strategy = CutStrategy::curvature;
  options.flattening.max_iterations = 2;  // stopped well before convergence
  const FlattenJobResult stopped = run_flatten_job(bump.polygon_soup(), options);
  ASSERT_EQ(stopped.flattening.pieces.size(), 1u);
  ASSERT_FALSE(stopped.flattening.pieces[0].converged);
  options.flattening.max_iterations = 100;
  FlattenJobResult local_global = stopped, preconditioned = stopped;
  relax_further(local_global.cut.opened, local_global.positions, local_global.flattening, options.flattening);
  options.flattening.preconditioned_from = 3;
  relax_further(preconditioned.cut.opened, preconditioned.positions, preconditioned.flattening, options.flattening);
  const PieceFlattening& piece = preconditioned.flattening.pieces[0];
  const PieceFlattening& reference = local_global.flattening.pieces[0];
  EXPECT_TRUE(piece.converged);
  EXPECT_EQ(piece.solver_failures, 0);
  EXPECT_NEAR(piece.final_energy, reference.final_energy, 1e-4 * reference.final_energy);
  EXPECT_EQ(flipped_triangles(preconditioned), 0u);
  EXPECT_NE(preconditioned.flattening.uv, local_global.flattening.uv);  // the other path was taken
}

// Springs for every outline edge of `job`'s pattern, `stretch` times as long as the edge is laid out
// and a hundred times as stiff as the others (the seam-sides pass's weight).
OutlineSprings stiff_outline(const FlattenJobResult& job, double stretch) {
  OutlineSprings outline;
  for (auto e : job.cut.opened.topology.edges()) {
    if (!e.is_boundary()) continue;
    const auto a = static_cast<std::uint32_t>(e.v0().idx()), b = static_cast<std::uint32_t>(e.v1().idx());
    outline[outline_key(a, b)] = {stretch * distance(job.flattening.uv[a], job.flattening.uv[b]), 100.0};
  }
  return outline;
}

// Outline springs a hundred times as stiff as the others, each 2 % longer than its edge is laid out:
// the preconditioner carries their extra stiffness, so the preconditioned path pulls the outline to
// its rest lengths as closely as the local-global steps do.
TEST(SpringFlattening, StiffOutlineSpringsArePreconditionedToo) {
  const testing::Soup bump = gaussian_bump();
  FlattenJobOptions options;
  options.strategy = CutStrategy::curvature;
  const FlattenJobResult flattened = run_flatten_job(bump.polygon_soup(), options);
  ASSERT_EQ(flattened.flattening.pieces.size(), 1u);
  const OutlineSprings outline = stiff_outline(flattened, 1.02);
  // The outline edges' mean relative distance from their springs' rest lengths.
  const auto off_rest = [&](const FlattenJobResult& job) {
    double sum = 0.0;
    for (const auto& [key, spring] : outline) {
      const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xffffffffu);
      sum += std::abs(distance(job.flattening.uv[a], job.flattening.uv[b]) - spring.rest) / spring.rest;
    }
    return sum / static_cast<double>(outline.size());
  };
  FlattenJobResult local_global = flattened, preconditioned = flattened;
  relax_to_outline(local_global.cut.opened, local_global.positions, local_global.flattening, options.flattening, outline, 100);
  options.flattening.preconditioned_from = 3;
  relax_to_outline(preconditioned.cut.opened, preconditioned.positions, preconditioned.flattening, options.flattening, outline, 100);
  EXPECT_LT(off_rest(local_global), 0.5 * off_rest(flattened));
  EXPECT_LT(off_rest(preconditioned), 1.05 * off_rest(local_global));
  // Without the extra stiffness in the preconditioner its steps stalled short of the tolerance.
  EXPECT_TRUE(local_global.flattening.pieces[0].converged);
  EXPECT_TRUE(preconditioned.flattening.pieces[0].converged);
  EXPECT_EQ(preconditioned.flattening.pieces[0].solver_failures, 0);
  EXPECT_EQ(flipped_triangles(preconditioned), 0u);
  EXPECT_NE(preconditioned.flattening.uv, local_global.flattening.uv);
}

// The seam-sides passes: a second relax_to_outline() with the outline's rest lengths changed but its
// weights kept reuses the first's factorisations and takes the same steps, bit for bit, as one that
// factorises afresh; on either path (local-global, and L-BFGS with the threshold lowered).
TEST(SpringFlattening, OutlinePassesShareTheirFactorisations) {
  const testing::Soup bump = gaussian_bump();
  for (const std::size_t preconditioned_from : {std::size_t{30000}, std::size_t{3}}) {
    FlattenJobOptions options;
    options.strategy = CutStrategy::curvature;
    options.flattening.preconditioned_from = preconditioned_from;
    const FlattenJobResult flattened = run_flatten_job(bump.polygon_soup(), options);
    const OutlineSprings longer = stiff_outline(flattened, 1.02), shorter = stiff_outline(flattened, 0.99);
    FlattenJobResult shared = flattened, fresh = flattened;
    OutlineFactors factors;
    relax_to_outline(shared.cut.opened, shared.positions, shared.flattening, options.flattening, longer, 100, false, &factors);
    ASSERT_EQ(factors.size(), 1u);
    EXPECT_TRUE(factors[0].springs.has_value() || factors[0].preconditioner.has_value());
    relax_to_outline(shared.cut.opened, shared.positions, shared.flattening, options.flattening, shorter, 100, false, &factors);
    relax_to_outline(fresh.cut.opened, fresh.positions, fresh.flattening, options.flattening, longer, 100);
    relax_to_outline(fresh.cut.opened, fresh.positions, fresh.flattening, options.flattening, shorter, 100);
    EXPECT_EQ(shared.flattening.uv, fresh.flattening.uv) << "preconditioned_from " << preconditioned_from;
    EXPECT_EQ(shared.flattening.pieces[0].iterations, fresh.flattening.pieces[0].iterations);
    EXPECT_NE(shared.flattening.uv, flattened.flattening.uv);
  }
}

TEST(SpringFlattening, RemovingFlipsUntanglesAFoldInPlace) {
  FlattenJobResult job = flatten(gaussian_bump(), CutStrategy::curvature);
  ASSERT_EQ(job.flattening.pieces.size(), 1u);
  ASSERT_EQ(flipped_triangles(job), 0u);
  // One vertex near the middle pushed across its ring, past its neighbours: a local fold.
  const std::vector<Vec2> flat = job.flattening.uv;
  Vec2 centre = {0.0, 0.0};
  for (const Vec2& q : flat) centre = {centre[0] + q[0] / static_cast<double>(flat.size()), centre[1] + q[1] / static_cast<double>(flat.size())};
  std::size_t dragged = 0;
  for (std::size_t v = 0; v < flat.size(); ++v) {
    if (distance(flat[v], centre) < distance(flat[dragged], centre)) dragged = v;
  }
  job.flattening.uv[dragged][0] += 0.4;  // the bump's edges are about 0.125 long
  ASSERT_GT(flipped_triangles(job), 0u);
  remove_flips(job.cut.opened, job.positions, job.flattening);
  EXPECT_EQ(flipped_triangles(job), 0u);
  // Put back near where it was, and the pattern as a whole is the relaxed one again, not a new one.
  EXPECT_LT(distance(job.flattening.uv[dragged], flat[dragged]), 0.05);
  const PatternMetrics before = measure_pattern(job.cut.graph, job.cut.cut, job.cut.opened, job.positions, flat);
  const PatternMetrics after = measure_pattern(job.cut.graph, job.cut.cut, job.cut.opened, job.positions, job.flattening.uv);
  EXPECT_LT(after.area_distortion, 1.1 * before.area_distortion);
}

TEST(SpringFlattening, RemovingFlipsStartsAgainFromTutteWhenTheWholePieceIsMirrored) {
  FlattenJobResult job = flatten(gaussian_bump(), CutStrategy::curvature);
  for (Vec2& q : job.flattening.uv) q[1] = -q[1];  // every triangle flipped: nothing to untangle locally
  const std::size_t faces = job.cut.opened.faces.size();
  ASSERT_EQ(flipped_triangles(job), faces);
  remove_flips(job.cut.opened, job.positions, job.flattening);
  EXPECT_EQ(flipped_triangles(job), 0u);
  const PatternMetrics metrics = measure_pattern(job.cut.graph, job.cut.cut, job.cut.opened, job.positions, job.flattening.uv);
  // Relaxed from the circle, not left crowded in it: 0.0023 measured, held to 3x that.
  EXPECT_LT(metrics.area_distortion, 0.007);
}

TEST(SpringFlattening, FurtherIterationsGiveWhatRelaxingFurtherGives) {
  // A piece relaxed on at once with its own factorisation ends where relax_further() takes it.
  const testing::Soup bump = gaussian_bump();
  FlattenJobOptions options;
  options.strategy = CutStrategy::curvature;
  const FlattenJobResult job = run_flatten_job(bump.polygon_soup(), options);
  FlatteningOptions round;
  round.max_iterations = 2;  // stopped well before convergence
  Flattening later = flatten_pieces(job.cut.opened, job.positions, round);
  ASSERT_FALSE(later.pieces[0].converged);
  relax_further(job.cut.opened, job.positions, later);
  const Flattening at_once = flatten_pieces(job.cut.opened, job.positions, round, {}, {}, 100);
  // The same steps but for the order of the springs' sums.
  const PieceFlattening &a = at_once.pieces[0], &b = later.pieces[0];
  EXPECT_TRUE(a.converged);
  EXPECT_TRUE(b.converged);
  EXPECT_GT(a.iterations, 2);
  EXPECT_EQ(a.initial_energy, b.initial_energy);
  EXPECT_NEAR(a.final_energy, b.final_energy, 1e-4 * b.final_energy);
  double farthest = 0.0;
  for (std::size_t v = 0; v < at_once.uv.size(); ++v) farthest = std::max(farthest, distance(at_once.uv[v], later.uv[v]));
  EXPECT_LT(farthest, 1e-3);  // the patch is 2 units across
}

TEST(SpringFlattening, SettledPiecesAreKeptAsTheyAre) {
  testing::Soup two = testing::cone(4, 12, 1.0, 0.5);
  testing::Soup other = testing::cone(4, 12, 1.0, 0.5);
  for (auto& v : other.vertices) v[2] += 10;
  two.append(other);
  const FlattenJobResult job = flatten(two, CutStrategy::curvature);
  ASSERT_EQ(job.cut.opened.pieces.size(), 2u);
  // Start from a layout whose piece 1 is squashed: it is relaxed again, piece 0 is kept.
  std::vector<Vec2> start = job.flattening.uv;
  for (std::size_t f = 0; f < job.cut.opened.faces.size(); ++f) {
    if (job.cut.opened.piece[f] != 1) continue;
    for (std::uint32_t v : job.cut.opened.faces[f]) start[v] = {job.flattening.uv[v][0], 0.5 * job.flattening.uv[v][1]};
  }
  PieceFlattening kept;
  kept.iterations = 12345;  // a report that only the settled piece can carry
  const std::vector<std::optional<PieceFlattening>> settled = {kept, std::nullopt};
  const Flattening result = flatten_pieces(job.cut.opened, job.positions, {}, start, settled);
  ASSERT_EQ(result.pieces.size(), 2u);
  EXPECT_EQ(result.pieces[0].iterations, 12345);
  EXPECT_NE(result.pieces[1].iterations, 12345);
  for (std::size_t f = 0; f < job.cut.opened.faces.size(); ++f) {
    for (std::uint32_t v : job.cut.opened.faces[f]) {
      if (job.cut.opened.piece[f] == 0) {
        EXPECT_EQ(result.uv[v], start[v]) << "vertex " << v;
      }
    }
  }
  EXPECT_NE(result.uv, start);
}

TEST(SpringFlattening, PiecesAreLaidOutSideBySideWithoutOverlap) {
  testing::Soup two = testing::cone(4, 12, 1.0, 0.5);
  testing::Soup other = testing::cone(4, 12, 1.0, 0.5);
  for (auto& v : other.vertices) v[2] += 10;
  two.append(other);
  const FlattenJobResult result = flatten(two);
  ASSERT_EQ(result.cut.opened.pieces.size(), 2u);
  double right_of_first = -1e300, left_of_second = 1e300;
  for (std::size_t f = 0; f < result.cut.opened.faces.size(); ++f) {
    for (std::uint32_t v : result.cut.opened.faces[f]) {
      const double x = result.flattening.uv[v][0];
      if (result.cut.opened.piece[f] == 0) right_of_first = std::max(right_of_first, x);
      else left_of_second = std::min(left_of_second, x);
    }
  }
  EXPECT_LT(right_of_first, left_of_second);
}

}  // namespace
}  // namespace flatcut
