#include "core/flatten/spring_relaxation.h"

#include <algorithm>
#include <cmath>

#include "core/flatten/unfolding.h"
#include "core/numerics/anderson_acceleration.h"
#include "core/numerics/lbfgs.h"

namespace flatcut::flattening {
namespace {

// relax_preconditioned()'s initial inverse Hessian is this times the inverse of the preconditioner.
constexpr double preconditioner_scale = 0.5;

// The unknowns of a layout's first `vertices` vertices but the pinned first one, as one array (Vec2 is
// two packed doubles).
std::span<double> unknowns_of(std::vector<Vec2>& uv, std::size_t vertices) {
  static_assert(sizeof(Vec2) == 2 * sizeof(double));
  return {uv[1].data(), 2 * (vertices - 1)};
}

}  // namespace

Springs SpringRelaxation::springs_of(const std::vector<std::uint32_t>& faces) const {
  const TriMesh& mesh = layout_.opened().topology;
  Springs springs;
  springs.reserve(3 * faces.size());  // about 3/2 edges and as many hinges per face
  for (std::uint32_t f : faces) {
    for (auto h : mesh.fh_range(mesh.face_handle(static_cast<int>(f)))) {
      const auto from = static_cast<std::uint32_t>(mesh.from_vertex_handle(h).idx());
      const auto to = static_cast<std::uint32_t>(mesh.to_vertex_handle(h).idx());
      const auto opposite = mesh.opposite_halfedge_handle(h);
      const auto other = mesh.face_handle(opposite);
      const bool shared = other.is_valid() && layout_.is_placed(static_cast<std::uint32_t>(other.idx()));
      // A shared edge once (from its smaller-index halfedge), an edge on the set's rim from its face.
      if (shared && h.idx() > opposite.idx()) continue;
      const Vec3 &p_from3 = layout_.position(from), &p_to3 = layout_.position(to);
      // An edge with no face across it is on the piece's outline, not only on the placed set's rim.
      const double weight = other.is_valid() ? 1.0 : options_.outline_weight;
      const auto given = !other.is_valid() && outline_ != nullptr ? outline_->find(outline_key(from, to)) : OutlineSprings::const_iterator{};
      if (!other.is_valid() && outline_ != nullptr && given != outline_->end()) {
        springs.push_back({layout_.local(from), layout_.local(to), given->second.rest, given->second.weight});
      } else {
        springs.push_back({layout_.local(from), layout_.local(to), distance(p_from3, p_to3), weight});
      }
      if (!shared || !options_.hinge_springs) continue;
      const auto c = static_cast<std::uint32_t>(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)).idx());
      const auto d = static_cast<std::uint32_t>(mesh.to_vertex_handle(mesh.next_halfedge_handle(opposite)).idx());
      // Unfold the two triangles about from->to: c lies left of it, d right.
      const Vec2 p_from{0.0, 0.0}, p_to{distance(p_from3, p_to3), 0.0};
      const Vec3 &p_c3 = layout_.position(c), &p_d3 = layout_.position(d);
      const Vec2 p_c = apex_left_of(p_from, p_to, distance(p_from3, p_c3), distance(p_to3, p_c3));
      const Vec2 p_d = apex_left_of(p_to, p_from, distance(p_to3, p_d3), distance(p_from3, p_d3));
      springs.push_back({layout_.local(c), layout_.local(d), distance(p_c, p_d)});
    }
  }
  return springs;
}

void SpringRelaxation::set_springs(Springs springs, std::size_t system_size) {
  springs_ = std::move(springs);
  system_size_ = system_size;
  spring_system_.reset();
}

double SpringRelaxation::energy(const std::vector<Vec2>& uv) const {
  double total = 0.0;
  for (const Spring& s : springs_) {
    const double stretch = distance(uv[s.a], uv[s.b]) - s.rest;
    total += 0.5 * options_.spring_constant * s.weight * stretch * stretch;
  }
  return total;
}

// E at uv, and its gradient per vertex into `gradient` (vertex 0's left at zero: it is pinned).
double SpringRelaxation::energy_and_gradient(const std::vector<Vec2>& uv, std::vector<Vec2>& gradient) const {
  std::fill(gradient.begin(), gradient.end(), Vec2{0.0, 0.0});
  double total = 0.0;
  for (const Spring& s : springs_) {
    const Vec2& p = uv[s.a];
    const Vec2& q = uv[s.b];
    const double length = distance(p, q);
    const double stretch = length - s.rest;
    total += 0.5 * options_.spring_constant * s.weight * stretch * stretch;
    if (!(length > 0)) continue;  // a collapsed spring's gradient has no direction: none
    const double f = options_.spring_constant * s.weight * stretch / length;
    const double gx = f * (p[0] - q[0]), gy = f * (p[1] - q[1]);
    gradient[s.a][0] += gx, gradient[s.a][1] += gy;
    gradient[s.b][0] -= gx, gradient[s.b][1] -= gy;
  }
  gradient[0] = {0.0, 0.0};
  return total;
}

// The global step's matrix for springs_: their graph Laplacian over the system's vertices, unknown
// v - 1 for vertex v (vertex 0 is pinned).
void SpringRelaxation::factorise_springs() {
  Entries entries;
  entries.reserve(4 * springs_.size());
  const auto unknown = [](std::uint32_t v) { return v > 0 ? v - 1 : held; };
  for (const Spring& s : springs_) add_edge(entries, unknown(s.a), unknown(s.b), s.weight);
  spring_system_.emplace(system_size_ - 1, entries);
}

// The relaxations' stop after a step lowered the energy from `before` to `after`: by less than
// relative_tolerance of it, or to where nothing is left to relax (`negligible`, relax()'s).
bool SpringRelaxation::stops(double before, double after, double negligible) const {
  return (before - after) / before < options_.relative_tolerance || after <= negligible;
}

void SpringRelaxation::relax(PieceFlattening& report, int max_iterations) {
  const double current = energy(layout_.uv);
  if (report.iterations == 0) report.initial_energy = current;  // a report that has taken no step yet
  report.final_energy = current;
  report.status = RelaxationStatus::iteration_cap;
  double rest_squares = 0.0;
  for (const Spring& s : springs_) rest_squares += s.rest * s.rest;
  // The energy of a 1e-9 relative stretch on every spring counts as none.
  const double negligible = 0.5 * options_.spring_constant * 1e-18 * rest_squares;
  if (current <= negligible || system_size_ < 2) {
    report.converged = true;
    report.status = RelaxationStatus::converged;
    return;
  }
  const bool whole_piece = system_size_ == layout_.vertex_count();
  if (!preconditioner_ && whole_piece && system_size_ >= options_.preconditioned_from) precondition_by_cotangent_laplacian();
  if (preconditioner_ && !preconditioner_->ok()) {  // not positive definite: the layout kept as it is
    ++report.solver_failures;
    report.status = RelaxationStatus::solver_failed;
    return;
  }
  if (preconditioner_ && whole_piece) {
    relax_preconditioned(report, max_iterations, negligible);
  } else {
    relax_local_global(report, max_iterations, negligible);
  }
  if (report.converged) report.status = RelaxationStatus::converged;
}

// Local-global minimisation of eq. 4. Each spring's term 1/2 (|P_a P_b| - d)^2 equals the least value
// of 1/2 |P_a - P_b - d t|^2 over unit directions t, so the energy is minimised alternately over the
// directions (local: t = (P_a - P_b) / |P_a - P_b|) and over the positions (global: one sparse linear
// solve with the springs' graph Laplacian, factorised once; the first vertex stays put, as the energy
// does not see translations). Neither step can raise the energy, so it decreases monotonically.
void SpringRelaxation::relax_local_global(PieceFlattening& report, int max_iterations, double negligible) {
  const std::size_t n = system_size_;
  std::vector<Vec2>& uv = layout_.uv;
  double current = report.final_energy;
  if (!spring_system_) factorise_springs();
  if (!spring_system_->ok()) {  // not positive definite: the layout kept as it is
    ++report.solver_failures;
    report.status = RelaxationStatus::solver_failed;
    return;
  }
  PlanarSolver& solver = *spring_system_;
  const Vec2 pinned = uv[0];
  // Whole layouts, so that the vertices past the system (not placed yet) keep their places.
  std::vector<Vec2> next_uv = uv, candidate = uv;
  // G: the local step (each spring's direction) and then the global one (the positions), from the
  // layout into next_uv.
  const auto local_global_step = [&] {
    next_uv[0] = pinned;
    Vec2* rhs = next_uv.data() + 1;
    std::fill(rhs, rhs + (n - 1), Vec2{0.0, 0.0});
    for (const Spring& s : springs_) {
      const Vec2& p = uv[s.a];
      const Vec2& q = uv[s.b];
      const double length = distance(p, q);
      // A collapsed spring has no direction: any unit vector will do.
      const double tx = length > 0 ? (p[0] - q[0]) / length : 1.0, ty = length > 0 ? (p[1] - q[1]) / length : 0.0;
      const double fx = s.weight * s.rest * tx, fy = s.weight * s.rest * ty;
      if (s.a > 0) rhs[s.a - 1][0] += fx, rhs[s.a - 1][1] += fy;
      if (s.b > 0) rhs[s.b - 1][0] -= fx, rhs[s.b - 1][1] -= fy;
      // The pinned vertex's side of the Laplacian moves to the right-hand side.
      if (s.a == 0 && s.b > 0) rhs[s.b - 1][0] += s.weight * pinned[0], rhs[s.b - 1][1] += s.weight * pinned[1];
      if (s.b == 0 && s.a > 0) rhs[s.a - 1][0] += s.weight * pinned[0], rhs[s.a - 1][1] += s.weight * pinned[1];
    }
    solver.solve_in_place(std::span<Vec2>(rhs, n - 1));
  };
  // Anderson acceleration over the last 5 steps, its iterate kept only when its energy is below that of
  // the plain step G(x), so the energy still falls monotonically.
  AndersonAcceleration anderson(2 * (n - 1), 5);
  while (report.iterations < max_iterations) {
    ++report.iterations;
    local_global_step();
    if (keep_orientation_ && !layout_.step_keeping_shapes(next_uv)) {
      report.status = RelaxationStatus::blocked;
      break;
    }
    double next = energy(next_uv);
    if (anderson.accelerate(unknowns_of(uv, n), unknowns_of(next_uv, n), unknowns_of(candidate, n)) &&
        !(keep_orientation_ && !layout_.keeps_shapes(candidate))) {
      const double candidate_energy = energy(candidate);
      if (candidate_energy < next) next_uv.swap(candidate), next = candidate_energy;
    }
    if (!(next < current)) {  // the directions were already optimal: a fixed point
      report.converged = true;
      break;
    }
    const bool stop = stops(current, next, negligible);
    uv.swap(next_uv);
    current = next;
    if (stop) {
      report.converged = true;
      break;
    }
  }
  report.final_energy = current;
}

// A large piece that was not unfolded (relaxed further from a layout) gets the unfolding's cotangent
// Laplacian all the same, and the springs' extra stiffness on top where they weigh more than one (the
// outline springs): relax_preconditioned() takes the Laplacian for half the springs' Hessian.
void SpringRelaxation::precondition_by_cotangent_laplacian() {
  std::vector<EdgeWeight> extra;
  for (const Spring& s : springs_) {
    if (s.weight > 1.0) extra.push_back({s.a, s.b, preconditioner_scale * (s.weight - 1.0)});
  }
  preconditioner_.emplace(factorise_cotangent_laplacian(layout_, extra));
}

// relax() for a piece with a preconditioner: L-BFGS (numerics/lbfgs.h) over every vertex but the
// pinned one, its initial inverse Hessian half the inverse of the unfolding's cotangent Laplacian M.
// Both M and the springs' Laplacian are Laplacians of the piece's mesh, the springs' weighing about
// twice as much (hinges included), so M / 2 stands in for the latter: the full step is accepted nearly
// always, without the springs' own, twice as dense, factorisation. Each step: one solve with M and one
// or two evaluations of E by Armijo backtracking, so the energy falls monotonically; the stop is
// relax()'s.
void SpringRelaxation::relax_preconditioned(PieceFlattening& report, int max_iterations, double negligible) {
  const std::size_t n = layout_.vertex_count();
  std::vector<Vec2>& uv = layout_.uv;
  constexpr double armijo = 1e-4;
  // The history holds steps and gradient changes of the unknowns, vertex 0 left out.
  LbfgsHistory history(2 * (n - 1), 5);
  std::vector<Vec2> gradient(n), trial_gradient(n), direction(n), trial(n);
  double current = energy_and_gradient(uv, gradient);
  const auto apply_preconditioner = [&](std::span<double> q) {
    static_assert(sizeof(Vec2) == 2 * sizeof(double));
    preconditioner_->solve_in_place(std::span<Vec2>(reinterpret_cast<Vec2*>(q.data()), n - 1));
    for (double& value : q) value *= preconditioner_scale;
  };
  while (report.iterations < max_iterations) {
    ++report.iterations;
    direction = gradient;
    history.apply_inverse_hessian(unknowns_of(direction, n), apply_preconditioner);
    const double slope = -history.dot(unknowns_of(gradient, n), unknowns_of(direction, n));  // along -direction
    if (!(slope < 0)) {  // not a descent direction: start the history over
      if (history.empty()) break;
      history.clear();
      continue;
    }
    double step = 1.0, next = current;
    bool accepted = false;
    for (int halvings = 0; halvings < 30 && !accepted; ++halvings, step /= 2) {
      for (std::size_t v = 0; v < n; ++v) trial[v] = {uv[v][0] - step * direction[v][0], uv[v][1] - step * direction[v][1]};
      next = energy_and_gradient(trial, trial_gradient);
      accepted = next <= current + armijo * step * slope && !(keep_orientation_ && !layout_.keeps_shapes(trial));
    }
    if (!accepted) {  // blocked (no step keeps shapes), or at the energy's floor: not converged
      report.status = RelaxationStatus::blocked;
      break;
    }
    history.push(unknowns_of(uv, n), unknowns_of(trial, n), unknowns_of(gradient, n), unknowns_of(trial_gradient, n));
    const bool stop = stops(current, next, negligible);
    uv.swap(trial);
    gradient.swap(trial_gradient);
    current = next;
    if (stop) {
      report.converged = true;
      break;
    }
  }
  report.final_energy = current;
}

}  // namespace flatcut::flattening
