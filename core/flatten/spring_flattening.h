// Spring-mass flattening (paper section 4.3, after Wang, Smith and Yuen, CAD 34(11), 2002): each piece
// of the opened mesh is laid into the plane triangle by triangle, then the planar spring system is
// relaxed by minimising eq. 4,
//   E = sum over springs of 1/2 C (|P_i P_j| - d_ij)^2,
// with a spring along every edge (rest length its 3D length) and, optionally, one across the two
// triangles of every interior edge (rest length the distance between their far corners once the pair
// is unfolded flat), which keeps angles and shear as the energy model does.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <algorithm>
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "core/cut/open_along_seams.h"
#include "core/mesh/vector_math.h"
#include "core/numerics/planar_solver.h"

namespace flatcut {

struct FlatteningOptions {
  bool hinge_springs = true;          // springs across the two triangles of each interior edge
  int max_iterations = 100;           // local-global steps of the final relaxation
  int partial_iterations = 10;        // of each relaxation of the partial system while placing
  // The placement relaxes its partial systems only while they hold fewer vertices than this. Past it
  // each one costs a factorisation as large as the piece's own, and the rest of the piece is placed
  // from a relaxed core, to the same pattern (docs/decisions.md, "max_partial_vertices").
  std::size_t max_partial_vertices = 30000;
  double relative_tolerance = 1e-6;   // stop once a step lowers the energy by less than this fraction
  double spring_constant = 1.0;       // C of eq. 3; scales the energy, not the result
  // The springs along the pieces' outlines (seams and the surface's own boundary) weigh this many
  // times C: stiffer, they keep each outline edge nearer its 3D length, so that a seam's two sides
  // come out nearly equal, at the price of more distortion inside (docs/benchmarks.md).
  double outline_weight = 1.0;
  // As-rigid-as-possible steps between the placement and the spring relaxation: they undo folds that
  // the spring energy, which does not see orientation, would keep (0: the energy model alone).
  int unfold_iterations = 30;
  // Pieces of at least this many vertices are relaxed by L-BFGS preconditioned with the unfolding's
  // factorised cotangent Laplacian (a piece relaxed on from a layout gets that Laplacian factorised,
  // stiff outline springs added) instead of local-global steps, which need a factorisation of the
  // springs' own Laplacian: its hinge springs widen the stencil, which doubles the factor and the
  // solves (docs/decisions.md, "preconditioned_from").
  std::size_t preconditioned_from = 30000;
  // Those pieces take at most this many of the unfolding's steps: past the first few, the L-BFGS
  // steps, one solve with the same factor each, lower the spring energy further than the unfolding's
  // do (docs/decisions.md, "preconditioned_unfold_iterations").
  int preconditioned_unfold_iterations = 10;
};

// Springs for edges of the pieces' outlines in place of their own: an opened edge (outline_key()) to
// its spring's rest length and weight (times C), instead of its 3D length and outline_weight.
struct OutlineSpring {
  double rest = 0.0;
  double weight = 1.0;
};
using OutlineSprings = std::unordered_map<std::uint64_t, OutlineSpring>;
inline std::uint64_t outline_key(std::uint32_t a, std::uint32_t b) {
  return static_cast<std::uint64_t>(std::min(a, b)) << 32 | std::max(a, b);
}

// Why a piece's last relaxation stopped.
enum class RelaxationStatus {
  converged,      // by the tolerance
  iteration_cap,  // after its steps ran out
  blocked,        // every step would have turned a triangle over or crushed one (flip-free relaxations)
  solver_failed,  // its system could not be factorised: the layout kept as it was
};
const char* to_string(RelaxationStatus status);  // "converged", "iteration-cap", "blocked", "solver-failed"

struct PieceFlattening {
  double initial_energy = 0.0;  // after placing the triangles one by one
  double final_energy = 0.0;    // after relaxation; never above initial_energy
  int iterations = 0;
  bool converged = false;       // stopped by the tolerance; not by the iteration cap, nor (removing
                                // flips) by a step that would turn a triangle over
  RelaxationStatus status = RelaxationStatus::iteration_cap;
  // Factorisations that failed on the way (unfolding, Tutte's embedding, SLIM, the springs): each step
  // that failed left the layout as it was and the next one went on from there.
  int solver_failures = 0;
};

struct Flattening {
  std::vector<Vec2> uv;                  // per opened vertex, at true scale
  std::vector<PieceFlattening> pieces;   // per piece of the opened mesh
};

// positions: 3D position per opened vertex. Each piece must be a disk (open_along_seams guarantees
// it for the cuts of find_cut_graph). start: empty to place the triangles one by one, or a layout per
// opened vertex to relax instead (the flip-cut rounds start from the previous pattern, carried over to
// the mesh opened further). settled: per piece (may be shorter or empty), a report to keep with the
// piece's layout in `start` unchanged (the rounds pass the pieces that no flip cut has touched since
// they were relaxed to the end). further_iterations: a piece that ends with no flipped triangle and
// has not converged is relaxed on by up to this many steps as relax_further() takes them, with the
// factorisation it already has (relax_further() would factorise again). Deterministic.
Flattening flatten_pieces(const OpenedMesh& opened, std::span<const Vec3> positions, const FlatteningOptions& options = {},
                          std::span<const Vec2> start = {}, std::span<const std::optional<PieceFlattening>> settled = {},
                          int further_iterations = 0);

// The faces of each piece of `opened`, by piece.
std::vector<std::vector<std::uint32_t>> faces_by_piece(const OpenedMesh& opened);

// For the flattenings that keep settled pieces: if `settled` has a report for `piece` (whose faces are
// `faces`), copies its layout from `start` into result.uv, appends the report to result.pieces and
// returns true.
bool keep_settled_piece(const OpenedMesh& opened, const std::vector<std::uint32_t>& faces, std::span<const Vec2> start,
                        std::span<const std::optional<PieceFlattening>> settled, std::size_t piece, Flattening& result);

// Relaxes every piece of `flattening` that has not converged by up to options.max_iterations more
// steps: in a piece with no flipped triangle, steps that turn none over (so it gains none) and shrink
// none below a tenth of its 3D area (so none is crushed to a sliver); a piece
// with flipped triangles by free steps, or, unless `pieces_with_flips`, not at all (remove_flips()
// relaxes those itself). Adds to each piece's iterations and keeps its initial energy (a report with no
// iteration yet takes its layout's). The flatten job's step after flip-cut rounds that were relaxed
// only partly, and for the halves of a piece split where it overlapped itself.
void relax_further(const OpenedMesh& opened, std::span<const Vec3> positions, Flattening& flattening,
                   const FlatteningOptions& options = {}, bool pieces_with_flips = true);

// Makes every piece of `flattening` free of flipped triangles, leaving the pieces that have none as they
// are: the flipped triangles are untangled in place (untangle_foldovers on their neighbourhood with the
// rest held, widened until the flips are gone), or, failing that, the piece starts again from Tutte's
// embedding in a circle; the piece is then relaxed by the symmetric Dirichlet energy and last the
// springs by steps as relax_further() takes them. The flatten job's final pass when flip cuts leave
// flips behind.
void remove_flips(const OpenedMesh& opened, std::span<const Vec3> positions, Flattening& flattening,
                  const FlatteningOptions& options = {});

// Lays out anew each piece marked in `pieces` so that its outline does not cross itself: from Tutte's
// embedding, up to `iterations` steps of the symmetric Dirichlet energy on the piece and a scaffold of
// the free space around it (Jiang et al. 2017), which no step lets flip, so the outline stays simple;
// then the springs, by steps that keep it so. A piece whose embedding fails keeps its layout. Issue
// 23's pass for pieces that overlap themselves.
void lay_out_without_overlap(const OpenedMesh& opened, std::span<const Vec3> positions, Flattening& flattening,
                             const FlatteningOptions& options, const std::vector<bool>& pieces, int iterations);

// The factorisations a piece's spring relaxation made: the springs' Laplacian (local-global steps) and
// the preconditioner (L-BFGS). Both depend on the springs' weights alone, not on their rest lengths.
struct RelaxationFactors {
  std::optional<PlanarSolver> springs, preconditioner;
};
// Per piece, kept from one relax_to_outline() to the next over the same pieces whose outline springs
// keep their weights (only their rest lengths change): the seam-sides passes.
using OutlineFactors = std::vector<RelaxationFactors>;

// Relaxes each piece that has an edge in `outline` by up to `iterations` steps with those edges'
// springs as `outline` gives them, by steps that turn no triangle over and crush none (in a piece
// with flipped triangles, freely), and with keep_outlines_simple none that makes a piece's outline
// cross itself where it does not yet. Adds to each piece's iterations; a piece that converged stays
// so only if these steps converge too. With `factors`, each piece's system is factorised once across
// the calls that share them (the same steps, bit for bit, as without).
void relax_to_outline(const OpenedMesh& opened, std::span<const Vec3> positions, Flattening& flattening,
                      const FlatteningOptions& options, const OutlineSprings& outline, int iterations,
                      bool keep_outlines_simple = false, OutlineFactors* factors = nullptr);

}  // namespace flatcut
