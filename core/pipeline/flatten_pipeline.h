// A flatten job end to end: the cut job, then the strategy's rounds of flattening and cutting (strain
// cuts where the strain exceeds its bound, or the paper's flip cuts, section 4.4, while flipped
// triangles remain), the final spring-mass relaxation (eq. 4), splits of pieces that overlap
// themselves, each seam's two sides made equal, layout and metrics.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "core/pattern/face_strain.h"
#include "core/pattern/pattern_layout.h"
#include "core/pattern/pattern_metrics.h"
#include "core/flatten/spring_flattening.h"
#include "core/pipeline/cut_pipeline.h"
#include "core/pipeline/job_control.h"

namespace flatcut {

enum class CutStrategy {
  // The cuts that make disks, then rounds of a fast flattening and strain cuts (strain_cuts.h) from
  // where it stretched the surface past max_strain, until the bound holds, a round no longer lowers
  // the strain, or max_cuts are made.
  strain,
  curvature,  // section 4.2 only: cuts through the high-curvature vertices
  flips,      // section 4.4 only: the cuts that make disks, then cuts from flipped triangles
  automatic,  // "auto": curvature cuts, then flip cuts while any triangle is flipped
};

const char* to_string(CutStrategy strategy);
std::optional<CutStrategy> parse_cut_strategy(std::string_view name);

// A grain direction in 3D for the piece that holds an input face, or, without one, for every piece no
// face names.
struct GivenGrain {
  std::optional<std::uint64_t> face;
  Vec3 direction{};
};

struct FabricBound {
  double max_warp = 0.01;
  double max_weft = 0.03;
};

struct FlattenJobOptions {
  CutJobOptions cut;
  FlatteningOptions flattening;
  LayoutOptions layout;
  // With `auto`, cut.cut.max_candidate_share is 0.1 unless set: no curvature cuts where curvature is
  // spread evenly, the flip cuts deciding there.
  CutStrategy strategy = CutStrategy::strain;
  // The strain bound (face_strain.h): strain 0.05 lets any direction stretch or shrink by 5 %. The
  // strain strategy cuts until it holds on strain_quantile of each piece's area; every strategy's
  // result reports each piece against it.
  double max_strain = 0.05;
  double strain_quantile = 0.99;
  int max_cuts = 64;           // strain cuts added at most
  // A strain cut shorter than this share of its piece's diameter is not made: a dart too short to sew.
  double min_dart_length = 0.02;
  int max_strain_rounds = 6;   // rounds of flattening and strain cuts at most
  int rigid_iterations = 30;   // as-rigid-as-possible steps of each round's flattening at most (rigid_map.h)
  double rigid_tolerance = 1e-3;  // ... which stops once a step lowers its energy by this share or less
  int max_flip_cuts = 64;  // flip cuts added at most before the pattern is taken as it is
  // Spring steps of each flattening before its flips are counted, with flip cuts (strategies flips
  // and auto); the final pattern is then relaxed by up to flattening.max_iterations more. A round only
  // has to show where triangles flip (docs/decisions.md, "round_iterations").
  int round_iterations = 25;
  bool injective_fallback = true;  // remove_flips() on the final pattern if flips remain
  // Pieces whose pattern overlaps itself laid out anew without overlap after the final pass
  // (lay_out_without_overlap in spring_flattening.h: Tutte's embedding relaxed with a scaffold around
  // the piece, up to overlap_free_iterations steps), so that no outline crosses itself; off, such
  // pieces are split (max_overlap_cuts). Some 10-25 times the job's time (docs/benchmarks.md).
  bool overlap_free = false;
  int overlap_free_iterations = 200;
  // Pieces split where their pattern overlaps itself (overlap_split.h), at most; 0 keeps the overlaps.
  int max_overlap_cuts = 32;
  // No such split leaves a part with less than this share of the surface's 3D area, so that splits
  // leave no crumbs (issue 23); the pieces the input or the given seams make are not its to judge.
  double min_piece_share = 0.01;
  // The two sides of every seam made equal (equalise_seam_sides in the pipeline): each cut edge's two
  // copies relaxed towards their common length by springs seam_sides_weight times as stiff as the
  // others. Off: each side as the springs leave it.
  bool equal_seam_sides = true;
  double seam_sides_weight = 100.0;
  // false: no cut of flatcut's own choosing beyond the ones that make disks (no curvature, strain, flip
  // or overlap cut), so that the pieces are the ones the given seams (cut.given_seams) make; each piece
  // is still reported against the strain bound.
  bool automatic_cuts = true;
  // Grain directions (the `grain` parameter) by input face ids: each piece turned so that its grain
  // runs along x (pattern_layout.h); none: every piece by its principal axis. layout.grain is made
  // from these.
  std::vector<GivenGrain> grain;
  // A woven fabric's bounds along and across its grain (warp and weft strain, fabric_strain()), which
  // then replace max_strain's isotropic bound: a face is over the bound where either is over its own.
  // None: max_strain in every direction.
  std::optional<FabricBound> fabric;
  const JobControl* control = nullptr;  // progress and stopping; none by default
};

// Milliseconds of wall time in the parts of the flatten job after the cut; flatten_ms is their whole.
struct FlattenTimings {
  double rounds = 0.0;          // the flattenings, one per round of strain or flip cuts, and the cuts between them
  double final_pass = 0.0;      // removing the flips the rounds left (or relaxing them on without it)
  double overlap_splits = 0.0;  // splitting pieces that overlap themselves and relaxing the halves apart
  double seam_sides = 0.0;      // making each seam's two sides equal (equal_seam_sides)
  double layout = 0.0;          // the overlap share, and the pieces turned and laid side by side
};

// Where a piece stands against the strain bound, and why.
enum class PieceStatus {
  converged,      // the bound holds on strain_quantile of its area
  iteration_cap,  // the bound does not hold, and the strain strategy's rounds ran out
  bound_not_met,  // the bound does not hold, and `why` says what stopped the cuts
  solver_failed,  // a factorisation of its flattening failed: its layout is the last one that worked
};
const char* to_string(PieceStatus status);  // "converged", "iteration-cap", "bound-not-met", "solver-failed"

struct PieceReport {
  PieceStrain strain;
  PieceStatus status = PieceStatus::converged;
  std::string why;  // for bound_not_met and iteration_cap
  int rounds = 0;   // flattenings of the strain strategy it went through
  PieceGrain grain;  // how the layout turned it (its face an input face id)
  // With a fabric: its warp and weft strain (their share over the bound against max_warp, max_weft).
  std::optional<std::pair<PieceStrain, PieceStrain>> fabric;
  // With a symmetry plane: its mirror image (itself for a piece across the plane), and how far the
  // pair's layouts stay from each other's reflections, over the piece's 3D diameter: 0 but where
  // making a piece across the plane symmetric would have turned a triangle over.
  std::optional<std::uint32_t> mirror;
  double mirror_deviation = 0.0;
};

// Whether the pattern is fit to use: not when it is far from its surface (area distortion over 1), has
// flipped triangles, or a piece that did not converge; `problems` says which, in words.
struct PatternVerdict {
  bool good = true;
  std::vector<std::string> problems;
};

struct FlattenJobResult {
  CutJobResult cut;                 // seams (flip cuts included) and the opened mesh
  std::vector<Vec3> positions;      // 3D per opened vertex
  Flattening flattening;            // 2D per opened vertex, laid out
  PatternMetrics metrics;
  std::size_t flip_cuts = 0;
  std::size_t strain_cuts = 0;
  int strain_rounds = 0;            // flattenings of the strain strategy
  std::vector<PieceReport> piece_reports;  // per piece of the final pattern
  PatternVerdict verdict;
  bool injective_pass = false;      // flips remained after the flip cuts; the final pass kept orientation
  std::size_t overlap_cuts = 0;     // pieces split because they overlapped themselves
  double flatten_ms = 0.0;          // flattening, flip cuts and layout
  FlattenTimings flatten_timings;   // flatten_ms by part
};

// Throws what run_cut_job() throws for a refused mesh, and JobStopped when options.control asks.
FlattenJobResult run_flatten_job(const PolygonSoup& soup, const FlattenJobOptions& options = {});

// The grain directions with their input faces as mesh faces (a polygon's first triangle). Throws
// Error(invalid_parameter) naming the item for a face the input does not have or the intake dropped,
// and for a direction of zero length.
std::vector<GrainDirection> place_grain(const SurfaceMesh& mesh, std::size_t input_faces, std::span<const GivenGrain> grain);

}  // namespace flatcut
