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

  // entries: of an n x n symmetric matrix, both triangles given. Factorised in a fill-reducing order:
  // by Eigen's simplicial LDL^T (approximate minimum degree) below 200,000 unknowns, by CHOLMOD's
  // supernodal LL^T from there on (its dense blocks on BLAS pay off once the factor has large ones);
  // ok() tells whether that succeeded (the supernodal one needs the matrix positive definite).
  PlanarSolver(std::size_t n, std::span<const Entry> entries);
  ~PlanarSolver();
  PlanarSolver(PlanarSolver&&) noexcept;
  PlanarSolver& operator=(PlanarSolver&&) noexcept;

  bool ok() const { return ok_; }
  std::size_t size() const { return permuted_.size(); }

  // x: the right-hand side on entry (size() values), the solution on return. Requires ok().
  void solve_in_place(std::span<Vec2> x);

 private:
  struct Factor;  // Eigen's, kept out of this header
  std::unique_ptr<Factor> factor_;
  bool ok_ = false;
  std::vector<Vec2> permuted_;  // the right-hand side in the factor's order
};

}  // namespace flatcut
