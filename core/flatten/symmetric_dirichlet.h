// Flip-free relaxation of a planar triangulation towards its rest shapes: minimises the symmetric
// Dirichlet energy
//   E = sum over faces of A_f (|J_f|^2 + |J_f^-1|^2)
// (J_f the map from the face's rest triangle to its planar one, A_f its rest area) by the scalable
// locally injective mappings method of Rabinovich et al. (ACM TOG 36(2), 2017): each step solves a
// reweighted least-squares problem (one sparse factorisation) and the line search never lets a
// triangle's area reach 0. E grows without bound as a triangle degenerates, so from a layout with no
// flipped triangle the result has none. The flatten job's final pass relaxes with it the pattern whose
// folds it has untangled, or Tutte's embedding (no flips, but a crowded interior) where that failed.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "core/mesh/vector_math.h"

namespace flatcut {

struct SymmetricDirichletOptions {
  int max_iterations = 100;          // reweighted steps
  // Stop once a step lowers the energy by less than this fraction. The flatten job's final pass relaxes
  // the springs from where this stops, by steps that crush no triangle, which a loose start blocks
  // (docs/decisions.md, "SLIM's tolerance").
  double relative_tolerance = 1e-5;
};

struct SymmetricDirichletReport {
  double initial_energy = 0.0;
  double final_energy = 0.0;  // never above initial_energy; 4 * sum A_f for an isometry
  int iterations = 0;
  bool converged = false;
  bool solver_failed = false;  // a step's system could not be factorised: uv is the last good layout
  bool outline_crossed = false;  // bijective: the start's outline crosses itself, so uv is left as it was
};

// faces: corner indices into uv; rest: each face's corners in its own plane (counter-clockwise, the
// same corner order), e.g. the 3D triangle laid flat. uv must have no face of area <= 0 on entry.
SymmetricDirichletReport minimise_symmetric_dirichlet(std::span<const std::array<std::uint32_t, 3>> faces,
                                                      std::span<const std::array<Vec2, 3>> rest, std::vector<Vec2>& uv,
                                                      const SymmetricDirichletOptions& options = {});

// The same relaxation that also keeps the piece's outline from crossing itself (Jiang, Schaefer and
// Zorin 2017): a step of the piece alone is kept where the outline stays simple; else the step minimises
// the energy over the piece and a scaffold (scaffold.h), the free space around it triangulated anew from
// the current layout, and its line search keeps the scaffold's triangles from flipping too. outline: the
// piece's boundary loop (ids into uv). From a layout whose outline is simple (Tutte's embedding, say)
// the result's outline is simple: the piece lies flat without overlapping itself.
SymmetricDirichletReport minimise_symmetric_dirichlet_bijective(std::span<const std::array<std::uint32_t, 3>> faces,
                                                                std::span<const std::array<Vec2, 3>> rest,
                                                                std::span<const std::uint32_t> outline, std::vector<Vec2>& uv,
                                                                const SymmetricDirichletOptions& options = {});

}  // namespace flatcut
