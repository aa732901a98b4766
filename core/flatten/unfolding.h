// As-rigid-as-possible steps on a piece's layout (Liu et al. 2008, "A local/global approach to mesh
// parameterization"): each triangle's best rotation of its own flat copy (local; a rotation never
// mirrors, so folded triangles are pulled back over), then the positions closest to all of them
// (global, the cotangent Laplacian factorised once). The spring energy, which does not see
// orientation, would keep a fold; this step undoes folds first.
#pragma once

#include <optional>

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

}  // namespace flatcut::flattening
