// As-rigid-as-possible steps on a piece's layout (Liu et al. 2008, "A local/global approach to mesh
// parameterization"): each triangle's best rotation of its own flat copy (local; a rotation never
// mirrors, so folded triangles are pulled back over), then the positions closest to all of them
// (global, the cotangent Laplacian factorised once). The spring energy, which does not see
// orientation, would keep a fold; this step undoes folds first.
#pragma once

#include <optional>
#include <span>

#include "core/flatten/piece_layout.h"

namespace flatcut::flattening {

struct Unfolding {
  bool solver_failed = false;             // the Laplacian could not be factorised: the layout is unchanged
  std::optional<PlanarSolver> factor;     // kept when asked, for the spring relaxation's preconditioner
  int steps = 0;                          // taken
};

// `iterations` steps on layout.uv, vertex 0 held. keep_factor: return the factorised Laplacian, rounded
// to float (that halves the memory each solve reads; the global steps, taken as corrections from the
// current layout, reach the exact steps' fixed point all the same). accelerated: Anderson acceleration
// of the steps (anderson_acceleration.h), each accelerated iterate kept only where it lowers the
// energy; it costs a second local step per step and converges in several times fewer. An accelerated
// run stops early once a step lowers the energy by no more than relative_tolerance of it.
Unfolding unfold(PieceLayout& layout, int iterations, bool keep_factor, bool accelerated = false,
                 double relative_tolerance = 0.0);

// An edge's weight added to a Laplacian (local vertex ids).
struct EdgeWeight {
  std::uint32_t a, b;
  double weight;
};

// The Laplacian unfold() factorises (the piece's cotangent Laplacian, vertex 0 held, unknown v - 1 for
// vertex v) with `extra` added, factorised and rounded as unfold() keeps it: the spring relaxation's
// preconditioner for a piece that was not unfolded. Requires at least two vertices; check ok().
PlanarSolver factorise_cotangent_laplacian(const PieceLayout& layout, std::span<const EdgeWeight> extra = {});

}  // namespace flatcut::flattening
