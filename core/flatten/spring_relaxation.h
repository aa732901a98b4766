// The spring-mass energy of eq. 4 on a piece's layout and its minimisation: local-global steps with
// Anderson acceleration, or, for a large piece whose unfolding kept its factor, L-BFGS preconditioned
// with that factor.
//   E = sum over springs of 1/2 C w_ab (|P_a P_b| - d_ab)^2
// with a spring along every edge (rest length its 3D length; w_ab FlatteningOptions::outline_weight on
// the outline, else 1) and, optionally, one across the two
// triangles of every interior edge (rest length the distance between their far corners once the pair
// is unfolded flat).
#pragma once

#include <optional>
#include <vector>

#include "core/flatten/piece_layout.h"
#include "core/flatten/spring_flattening.h"

namespace flatcut::flattening {

struct Spring {
  std::uint32_t a, b;  // local vertex ids
  double rest;
  double weight = 1.0;  // times the spring constant
};
using Springs = HugePageVector<Spring>;

class SpringRelaxation {
 public:
  SpringRelaxation(PieceLayout& layout, const FlatteningOptions& options) : layout_(layout), options_(options) {}

  // Springs of the faces in `faces` (all of them placed): every edge once, and a hinge spring across
  // every edge whose two faces are both placed.
  Springs springs_of(const std::vector<std::uint32_t>& faces) const;
  // Sets the springs to relax, which join the first `system_size` vertices (all of them reached); their
  // system is factorised when first needed.
  void set_springs(Springs springs, std::size_t system_size);

  // Outline springs that springs_of() takes from `outline` (none: their own); it must outlive them.
  void use_outline(const OutlineSprings* outline) { outline_ = outline; }
  // Refuse any step that turns a triangle over or crushes it (PieceLayout::keeps_shapes).
  void keep_orientation(bool keep) { keep_orientation_ = keep; }
  // The unfolding's factorised cotangent Laplacian (unknown v - 1 for vertex v) of a large piece:
  // relax() of the whole piece then takes preconditioned L-BFGS steps. A whole piece of at least
  // FlatteningOptions::preconditioned_from vertices without one gets one factorised by relax().
  void use_preconditioner(PlanarSolver factor) { preconditioner_.emplace(std::move(factor)); }

  // The factorisations relax() made or was given; they serve again, through reuse_factors() after
  // set_springs(), for springs of the same weights.
  RelaxationFactors factors() const { return {spring_system_, preconditioner_}; }
  void reuse_factors(const RelaxationFactors& factors) {
    spring_system_ = factors.springs;
    preconditioner_ = factors.preconditioner;
  }

  // Minimises E over the layout's first system_size vertices (vertex 0 pinned) by up to max_iterations
  // steps in all of `report` (its iterations count on), the energy never rising; sets its energies,
  // whether it converged, and its status.
  void relax(PieceFlattening& report, int max_iterations);
  // E of a layout of the piece, with the springs set.
  double energy(const std::vector<Vec2>& uv) const;

 private:
  double energy_and_gradient(const std::vector<Vec2>& uv, std::vector<Vec2>& gradient) const;
  void factorise_springs();
  void precondition_by_cotangent_laplacian();
  bool stops(double before, double after, double negligible) const;
  void relax_local_global(PieceFlattening& report, int max_iterations, double negligible);
  void relax_preconditioned(PieceFlattening& report, int max_iterations, double negligible);

  PieceLayout& layout_;
  const FlatteningOptions& options_;
  bool keep_orientation_ = false;
  const OutlineSprings* outline_ = nullptr;
  Springs springs_;                            // of the system being relaxed
  std::size_t system_size_ = 0;                // the first this many vertices, which springs_ join
  std::optional<PlanarSolver> spring_system_;  // their global step's factorised matrix, once needed
  std::optional<PlanarSolver> preconditioner_;
};

}  // namespace flatcut::flattening
