// A sparse symmetric positive definite system factorised once and solved many times for planar
// right-hand sides (one Vec2 per unknown), as the global steps of the local-global flattening need.
// Both coordinates share one pass over the factor: the solves are bound by reading the factor from
// memory, so this halves their cost against solving the two columns one after the other.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "core/mesh/vector_math.h"

namespace flatcut {

class PlanarSolver {
 public:
  struct Entry {
    std::uint32_t row, col;
    double value;  // entries at the same place are summed
  };

  // How the factor is kept for the solves. exact: as factorised, in double precision. rounded: its
  // values rounded to float once factorised, half the bytes each solve reads: a supernodal factor's
  // solves get faster, a simplicial one's slower, where the conversions cost more than the bytes saved
  // (docs/decisions.md, "the rounded factor"). A
  // solve is then exactly one with a nearby symmetric positive definite matrix (the rounded factor's
  // product), relatively off the true solution by up to about the condition number times 6e-8: fit
  // for a preconditioner, or for corrections x += solve(b - A x), whose fixed point is exact; not for
  // a solution taken as it comes.
  enum class Storage { exact, rounded };

  // What the unknowns are, which chooses the factorisation (below). points: one per point (a vertex),
  // as in a Laplacian. point_coordinates: unknowns 2i and 2i+1 are point i's two coordinates (a
  // conformal map's u and v, which its matrix couples only at some points).
  enum class Unknowns { points, point_coordinates };

  // entries: of an n x n symmetric matrix, both triangles given. Factorised in a fill-reducing order:
  // by Eigen's simplicial LDL^T (approximate minimum degree) below 30,000 unknowns (400,000 for
  // point_coordinates), by CHOLMOD from there on (in a nested-dissection order, nested_dissection.h;
  // supernodal LL^T, its dense blocks on BLAS, where the factor is dense enough to pay for them, else
  // simplicial); ok() tells whether that succeeded (CHOLMOD needs the matrix positive definite).
  PlanarSolver(std::size_t n, std::span<const Entry> entries, Storage storage = Storage::exact,
               Unknowns unknowns = Unknowns::points);

  bool ok() const { return factor_ != nullptr; }
  std::size_t size() const { return permuted_.size(); }

  // x: the right-hand side on entry (size() values), the solution on return. Requires ok().
  void solve_in_place(std::span<Vec2> x);

  struct Factor;  // the factorising library's own storage, read in place (planar_solver.cpp)

 private:
  std::shared_ptr<const Factor> factor_;
  std::vector<Vec2> permuted_;  // the right-hand side in the factor's order
  std::vector<Vec2> below_;     // a supernodal solve's scratch: the rows below one supernode
};

}  // namespace flatcut
