#include "core/flatten/spring_flattening.h"

#include <algorithm>
#include <optional>

#include "core/flatten/flip_removal.h"
#include "core/flatten/piece_layout.h"
#include "core/flatten/placement.h"
#include "core/flatten/scaffold.h"
#include "core/flatten/spring_relaxation.h"
#include "core/flatten/symmetric_dirichlet.h"
#include "core/flatten/tutte_embedding.h"
#include "core/flatten/unfolding.h"

namespace flatcut {

const char* to_string(RelaxationStatus status) {
  switch (status) {
    case RelaxationStatus::converged: return "converged";
    case RelaxationStatus::iteration_cap: return "iteration-cap";
    case RelaxationStatus::blocked: return "blocked";
    case RelaxationStatus::solver_failed: return "solver-failed";
  }
  return "";
}

namespace {

using namespace flattening;

// One piece through the flattening's steps, in the orders the public functions below need.
class PieceSolver {
 public:
  PieceSolver(const OpenedMesh& opened, std::span<const Vec3> positions, const std::vector<std::uint32_t>& faces,
              const FlatteningOptions& options)
      : layout_(opened, positions, faces), relaxation_(layout_, options), options_(options) {}

  // Section 4.3: triangles placed one by one, then the spring system relaxed.
  PieceFlattening flatten(std::vector<Vec2>& uv) {
    place_triangles(layout_, relaxation_, options_);
    unfold_piece();
    return relax_all(uv);
  }

  // The same from the piece's layout in `start` instead of the placement.
  PieceFlattening flatten_from(std::span<const Vec2> start, std::vector<Vec2>& uv) {
    layout_.take_layout(start);
    unfold_piece();
    return relax_all(uv);
  }

  // The piece's layout in `uv` relaxed further, by steps that turn no triangle over if none is flipped;
  // with flipped triangles by free steps, or not at all unless `with_flips`.
  std::optional<PieceFlattening> relax_further(std::vector<Vec2>& uv, bool with_flips) {
    layout_.take_layout(uv);
    const bool flipped = layout_.any_flipped(layout_.uv);
    if (flipped && !with_flips) return std::nullopt;
    relaxation_.keep_orientation(!flipped);
    return relax_all(uv);
  }

  // The piece's layout in `uv` relaxed by up to `iterations` steps with the outline springs of
  // `outline`: steps that turn no triangle over if none is flipped.
  // `factors`, if given: those of an earlier call with springs of the same weights, used and kept.
  PieceFlattening relax_to_outline(std::vector<Vec2>& uv, const OutlineSprings& outline, int iterations, bool keep_outline_simple,
                                   RelaxationFactors* factors) {
    layout_.take_layout(uv);
    const bool flipped = layout_.any_flipped(layout_.uv);
    if (keep_outline_simple && !flipped && outline_is_simple(layout_.uv, layout_.local_boundary_loop())) layout_.keep_outline_simple();
    relaxation_.keep_orientation(!flipped);
    relaxation_.use_outline(&outline);
    relaxation_.set_springs(relaxation_.springs_of(layout_.placed_order()), layout_.vertex_count());
    if (factors != nullptr) relaxation_.reuse_factors(*factors);
    PieceFlattening report;
    relaxation_.relax(report, iterations);
    if (factors != nullptr) *factors = relaxation_.factors();
    layout_.put_layout(uv);
    return report;
  }

  // After flatten() or flatten_from(): a piece with no flipped triangle relaxed on by up to `iterations`
  // steps that keep orientation and shapes, reusing the factorised spring system.
  void relax_on(PieceFlattening& report, int iterations, std::vector<Vec2>& uv) {
    if (layout_.any_flipped(layout_.uv)) return;
    relaxation_.keep_orientation(true);
    report.converged = false;
    relaxation_.relax(report, report.iterations + iterations);
    layout_.put_layout(uv);
  }

  // From the piece's layout in `uv`, a layout with no flipped triangle: the flipped ones untangled in
  // place, or, failing that, Tutte's embedding in a circle; then relaxed by the symmetric Dirichlet
  // energy, whose barrier keeps every triangle the right way round, and last the springs by steps that
  // turn none over. A piece with no flips is left as it is. The symmetric Dirichlet energy does the
  // relaxing because the springs' flip-free steps are soon blocked from either start: a triangle the
  // untangling left below a tenth of its area may not shrink, and the springs' step shrinks some.
  std::optional<PieceFlattening> remove_flips(std::vector<Vec2>& uv) {
    layout_.take_layout(uv);
    if (!layout_.any_flipped(layout_.uv)) return std::nullopt;
    const std::vector<std::array<Vec2, 3>> rest = layout_.rest_triangles();
    if (!untangle_in_place(layout_, rest) && !embed_in_circle(layout_)) {
      // Neither start without flips could be made: the springs relax the layout as it is.
      ++solver_failures_;
      relaxation_.keep_orientation(false);
      return relax_all(uv);
    }
    relaxation_.keep_orientation(true);
    if (minimise_symmetric_dirichlet(layout_.faces(), rest, layout_.uv).solver_failed) ++solver_failures_;
    return relax_all(uv);
  }

  // The piece laid out anew so that its outline does not cross itself: Tutte's embedding in a circle
  // (no overlap), then up to `iterations` steps of the symmetric Dirichlet energy with the scaffold
  // around the piece (minimise_symmetric_dirichlet_bijective), which keep it so, and last the springs
  // by steps that turn no triangle over and keep the outline simple. nullopt, uv unchanged, where no
  // embedding could be made.
  std::optional<PieceFlattening> lay_out_without_overlap(std::vector<Vec2>& uv, int iterations) {
    layout_.take_layout(uv);
    const std::vector<std::array<Vec2, 3>> rest = layout_.rest_triangles();
    relaxation_.set_springs(relaxation_.springs_of(layout_.placed_order()), layout_.vertex_count());
    PieceFlattening report;
    report.initial_energy = relaxation_.energy(layout_.uv);
    if (!embed_in_circle(layout_)) return std::nullopt;
    const std::vector<std::uint32_t> outline = layout_.local_boundary_loop();
    SymmetricDirichletOptions slim;
    slim.max_iterations = iterations;
    slim.relative_tolerance = 1e-8;
    const SymmetricDirichletReport relaxed = minimise_symmetric_dirichlet_bijective(layout_.faces(), rest, outline, layout_.uv, slim);
    if (relaxed.outline_crossed) return std::nullopt;
    // Then the springs, by steps that turn no triangle over and keep the outline simple.
    layout_.keep_outline_simple();
    relaxation_.keep_orientation(true);
    PieceFlattening springs;
    relaxation_.relax(springs, options_.max_iterations);
    report.final_energy = springs.final_energy;
    report.iterations = relaxed.iterations + springs.iterations;
    report.converged = springs.converged;
    report.status = relaxed.solver_failed ? RelaxationStatus::solver_failed : springs.status;
    report.solver_failures = (relaxed.solver_failed ? 1 : 0) + springs.solver_failures;
    layout_.put_layout(uv);
    return report;
  }

 private:
  // A piece of options_.preconditioned_from vertices or more keeps its unfolding's factor, rounded, as
  // the spring relaxation's preconditioner, and takes fewer unfolding steps.
  bool is_large() const { return layout_.vertex_count() >= options_.preconditioned_from; }

  void unfold_piece() {
    const int iterations = is_large() ? std::min(options_.unfold_iterations, options_.preconditioned_unfold_iterations)
                                      : options_.unfold_iterations;
    Unfolding unfolding = unfold(layout_, iterations, is_large());
    if (unfolding.solver_failed) ++solver_failures_;
    if (unfolding.factor) relaxation_.use_preconditioner(std::move(*unfolding.factor));
  }

  PieceFlattening relax_all(std::vector<Vec2>& uv) {
    relaxation_.set_springs(relaxation_.springs_of(layout_.placed_order()), layout_.vertex_count());
    PieceFlattening report;
    relaxation_.relax(report, options_.max_iterations);
    report.solver_failures += solver_failures_;
    layout_.put_layout(uv);
    return report;
  }

  PieceLayout layout_;
  SpringRelaxation relaxation_;
  const FlatteningOptions& options_;
  int solver_failures_ = 0;  // of the steps before the last relaxation
};

}  // namespace

std::vector<std::vector<std::uint32_t>> faces_by_piece(const OpenedMesh& opened) {
  std::vector<std::vector<std::uint32_t>> faces(opened.pieces.size());
  for (std::uint32_t f = 0; f < opened.faces.size(); ++f) faces[opened.piece[f]].push_back(f);
  return faces;
}

bool keep_settled_piece(const OpenedMesh& opened, const std::vector<std::uint32_t>& faces, std::span<const Vec2> start,
                        std::span<const std::optional<PieceFlattening>> settled, std::size_t piece, Flattening& result) {
  if (piece >= settled.size() || !settled[piece]) return false;
  for (std::uint32_t f : faces) {
    for (std::uint32_t v : opened.faces[f]) result.uv[v] = start[v];
  }
  result.pieces.push_back(*settled[piece]);
  return true;
}

Flattening flatten_pieces(const OpenedMesh& opened, std::span<const Vec3> positions, const FlatteningOptions& options,
                          std::span<const Vec2> start, std::span<const std::optional<PieceFlattening>> settled,
                          int further_iterations) {
  Flattening result;
  result.uv.assign(opened.source_vertex.size(), {0.0, 0.0});
  const auto pieces = faces_by_piece(opened);
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    if (keep_settled_piece(opened, pieces[p], start, settled, p, result)) continue;
    PieceSolver solver(opened, positions, pieces[p], options);
    PieceFlattening report = start.empty() ? solver.flatten(result.uv) : solver.flatten_from(start, result.uv);
    if (further_iterations > 0 && !report.converged) solver.relax_on(report, further_iterations, result.uv);
    result.pieces.push_back(report);
  }
  return result;
}

void relax_further(const OpenedMesh& opened, std::span<const Vec3> positions, Flattening& flattening,
                   const FlatteningOptions& options, bool pieces_with_flips) {
  const auto pieces = faces_by_piece(opened);
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    PieceFlattening& piece = flattening.pieces[p];
    if (piece.converged) continue;
    const auto further = PieceSolver(opened, positions, pieces[p], options).relax_further(flattening.uv, pieces_with_flips);
    if (!further) continue;
    if (piece.iterations == 0) piece.initial_energy = further->initial_energy;  // a fresh report: its layout's energy
    piece.final_energy = further->final_energy;
    piece.iterations += further->iterations;
    piece.converged = further->converged;
    piece.status = further->status;
    piece.solver_failures += further->solver_failures;
  }
}

void relax_to_outline(const OpenedMesh& opened, std::span<const Vec3> positions, Flattening& flattening,
                      const FlatteningOptions& options, const OutlineSprings& outline, int iterations,
                      bool keep_outlines_simple, OutlineFactors* factors) {
  const auto pieces = faces_by_piece(opened);
  if (factors != nullptr) factors->resize(pieces.size());
  std::vector<bool> touched(pieces.size(), false);
  for (std::uint32_t f = 0; f < opened.faces.size(); ++f) {
    const auto& c = opened.faces[f];
    for (std::size_t k = 0; k < 3 && !touched[opened.piece[f]]; ++k) touched[opened.piece[f]] = outline.count(outline_key(c[k], c[(k + 1) % 3])) > 0;
  }
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    if (!touched[p]) continue;
    const PieceFlattening further = PieceSolver(opened, positions, pieces[p], options)
                                          .relax_to_outline(flattening.uv, outline, iterations, keep_outlines_simple,
                                                            factors != nullptr ? &(*factors)[p] : nullptr);
    PieceFlattening& piece = flattening.pieces[p];
    piece.iterations += further.iterations;
    piece.converged = further.converged;
    piece.status = further.status;
    piece.solver_failures += further.solver_failures;
  }
}

void remove_flips(const OpenedMesh& opened, std::span<const Vec3> positions, Flattening& flattening,
                  const FlatteningOptions& options) {
  const auto pieces = faces_by_piece(opened);
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    if (auto report = PieceSolver(opened, positions, pieces[p], options).remove_flips(flattening.uv)) flattening.pieces[p] = *report;
  }
}

void lay_out_without_overlap(const OpenedMesh& opened, std::span<const Vec3> positions, Flattening& flattening,
                             const FlatteningOptions& options, const std::vector<bool>& pieces, int iterations) {
  const auto faces = faces_by_piece(opened);
  for (std::size_t p = 0; p < faces.size(); ++p) {
    if (!pieces[p]) continue;
    if (auto report = PieceSolver(opened, positions, faces[p], options).lay_out_without_overlap(flattening.uv, iterations)) {
      flattening.pieces[p] = *report;
    }
  }
}

}  // namespace flatcut
