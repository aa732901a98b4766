// Untangling a planar triangulation in place: from a layout with flipped triangles, one with none that
// stays close to the faces' rest shapes, moving only the vertices it is allowed to. The method of
// Garanzha, Kaporin, Kudryavtseva, Protais, Ray and Sokolov, "Foldover-free maps in 50 lines of code"
// (ACM TOG 40(4), 2021): minimise
//   E_eps = sum over faces of A_f ((1 - theta) |J_f|^2 / chi(det J_f, eps) + theta (1 + det^2 J_f) / chi(det J_f, eps)),
//   chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2,
// (J_f the map from the face's rest triangle to its planar one, A_f its rest area) by L-BFGS, for a
// decreasing sequence of eps. chi is positive for every D, so E_eps is finite and smooth on a tangled
// layout, and as eps falls it becomes a barrier against det <= 0: a minimiser whose energy stays bounded
// has no flipped face. Unlike the symmetric Dirichlet energy it needs no flip-free start, which is why
// the flatten job's final pass can untangle the folds the spring relaxation leaves where they are,
// instead of starting the whole piece again from Tutte's embedding.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/mesh/vector_math.h"

namespace flatcut {

struct UntanglingOptions {
  double area_weight = 1.0 / 128;   // theta: the area term's share beside the shape term (the paper's value)
  int max_rounds = 100;             // values of eps, each minimised for
  int max_steps_per_round = 100;    // L-BFGS steps per value of eps
  // While faces are flipped, give up after this many rounds in a row that do not raise the least
  // det J, or after max_tangled_rounds in all: a fold that opens at all opens within a few rounds
  // (docs/decisions.md, "giving up on a fold").
  int max_stalled_rounds = 5;
  int max_tangled_rounds = 15;
  // Once no face is flipped, stop when a round lowers the energy by less than this fraction. The flatten
  // job relaxes the result further, so it need not be tight (docs/decisions.md, "the untangling's
  // tolerance").
  double relative_tolerance = 1e-3;
};

struct UntanglingReport {
  bool untangled = false;  // no face touching a movable vertex has det J <= 0
  int rounds = 0;
  int steps = 0;            // L-BFGS steps over all rounds
  double min_det = 0.0;     // the least det J over those faces at the end (1 for an isometric face)
};

// faces: corner indices into uv; rest: each face's corners in its own plane, counter-clockwise in the
// same corner order (the 3D triangle laid flat); movable: per vertex of uv, whether it may move. Only
// the faces with a movable corner take part; the others are left as they are, whatever their
// orientation. uv is changed in place (its movable vertices only) and ends where the search stopped,
// untangled or not.
UntanglingReport untangle_foldovers(std::span<const std::array<std::uint32_t, 3>> faces,
                                    std::span<const std::array<Vec2, 3>> rest, const std::vector<bool>& movable,
                                    std::vector<Vec2>& uv, const UntanglingOptions& options = {});

}  // namespace flatcut
