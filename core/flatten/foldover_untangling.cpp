#include "core/flatten/foldover_untangling.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/flatten/face_frame.h"
#include "core/numerics/lbfgs.h"

namespace flatcut {
namespace {

constexpr std::uint32_t fixed_corner = std::numeric_limits<std::uint32_t>::max();

// A face with a movable corner. J = sum over corners k of p_k (x) frame.gradient[k], p_k the corner's
// planar position: its unknowns (x[2 unknown], x[2 unknown + 1]) or, for a fixed corner, `held`.
struct ActiveFace {
  std::array<std::uint32_t, 3> unknown;
  std::array<Vec2, 3> held;
  FaceFrame frame;
};

ActiveFace active_face(const std::array<std::uint32_t, 3>& face, const std::array<Vec2, 3>& rest,
                       const std::vector<std::uint32_t>& unknown_of, const std::vector<Vec2>& uv) {
  ActiveFace active;
  active.frame = frame_of(rest);
  for (std::size_t k = 0; k < 3; ++k) {
    active.unknown[k] = unknown_of[face[k]];
    active.held[k] = uv[face[k]];
  }
  return active;
}

// chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2, in the form that does not cancel for D < 0.
double chi(double det, double eps) {
  const double root = std::sqrt(eps * eps + det * det);
  return det > 0 ? 0.5 * (det + root) : 0.5 * eps * eps / (root - det);
}

double chi_derivative(double det, double eps) { return 0.5 + 0.5 * det / std::sqrt(eps * eps + det * det); }

class Untangler {
 public:
  Untangler(std::vector<ActiveFace> faces, double area_weight) : faces_(std::move(faces)), theta_(area_weight) {}

  // E_eps at x, and its gradient into `gradient` unless that is empty; min_det_ the least det J.
  double energy(const std::vector<double>& x, double eps, std::vector<double>& gradient) {
    const bool with_gradient = !gradient.empty();
    if (with_gradient) std::fill(gradient.begin(), gradient.end(), 0.0);
    double total = 0.0;
    min_det_ = std::numeric_limits<double>::infinity();
    for (const ActiveFace& face : faces_) {
      std::array<Vec2, 3> p;
      for (std::size_t k = 0; k < 3; ++k) {
        p[k] = face.unknown[k] == fixed_corner ? face.held[k] : Vec2{x[2 * face.unknown[k]], x[2 * face.unknown[k] + 1]};
      }
      // Row s of J: the gradient of coordinate s over the rest triangle.
      std::array<std::array<double, 2>, 2> j{};
      for (std::size_t s = 0; s < 2; ++s) {
        for (std::size_t k = 0; k < 3; ++k) {
          j[s][0] += p[k][s] * face.frame.gradient[k][0];
          j[s][1] += p[k][s] * face.frame.gradient[k][1];
        }
      }
      const double det = j[0][0] * j[1][1] - j[0][1] * j[1][0];
      min_det_ = std::min(min_det_, det);
      const double c = chi(det, eps);
      const double shape = (j[0][0] * j[0][0] + j[0][1] * j[0][1] + j[1][0] * j[1][0] + j[1][1] * j[1][1]) / c;
      const double area_term = (1 + det * det) / c;
      total += face.frame.area * ((1 - theta_) * shape + theta_ * area_term);
      if (!with_gradient) continue;
      const double dc = chi_derivative(det, eps);
      // d det / d J: row s of the cofactor matrix.
      const std::array<std::array<double, 2>, 2> cofactor = {{{j[1][1], -j[1][0]}, {-j[0][1], j[0][0]}}};
      for (std::size_t s = 0; s < 2; ++s) {
        std::array<double, 2> d_row;  // dE_f / d (row s of J)
        for (std::size_t c2 = 0; c2 < 2; ++c2) {
          const double d_shape = (2 * j[s][c2] - shape * dc * cofactor[s][c2]) / c;
          const double d_area = cofactor[s][c2] * (2 * det - area_term * dc) / c;
          d_row[c2] = face.frame.area * ((1 - theta_) * d_shape + theta_ * d_area);
        }
        for (std::size_t k = 0; k < 3; ++k) {
          if (face.unknown[k] == fixed_corner) continue;
          gradient[2 * face.unknown[k] + s] += d_row[0] * face.frame.gradient[k][0] + d_row[1] * face.frame.gradient[k][1];
        }
      }
    }
    return total;
  }

  double min_det() const { return min_det_; }

  // Minimises E_eps from x by L-BFGS (Nocedal and Wright, algorithm 7.4, with a backtracking Armijo
  // search): at most max_steps steps, fewer once the gradient has fallen to a thousandth of its first
  // size or no step lowers the energy. Returns the steps taken; x, `value` and min_det_ end at the last
  // point.
  int minimise(std::vector<double>& x, double eps, int max_steps, double longest_first_step, double& value) {
    const std::size_t n = x.size();
    LbfgsHistory history(n, 8, 1e-12);
    std::vector<double> gradient(n), next_gradient(n), direction(n), trial(n), none;
    value = energy(x, eps, gradient);
    const double first_norm = norm(gradient);
    int steps = 0;
    for (; steps < max_steps; ++steps) {
      if (norm(gradient) <= 1e-3 * first_norm) break;
      // direction = -H gradient, H0 = gamma I (the steepest step's bound before any pair is kept).
      direction = gradient;
      const double scale = history.empty() ? steepest_scale(gradient, longest_first_step) : history.newest_scale();
      history.apply_inverse_hessian(direction, [scale](std::span<double> q) {
        for (double& d : q) d *= scale;
      });
      for (double& d : direction) d = -d;
      double slope = dot(gradient, direction);
      if (!(slope < 0)) {  // not a descent direction: start the history again
        history.clear();
        const double steepest = steepest_scale(gradient, longest_first_step);
        for (std::size_t v = 0; v < n; ++v) direction[v] = -gradient[v] * steepest;
        slope = dot(gradient, direction);
      }
      // The gradient comes with each trial: the first one is nearly always taken.
      double t = 1.0, next = value;
      for (int halvings = 0; halvings < 50; ++halvings, t /= 2) {
        for (std::size_t v = 0; v < n; ++v) trial[v] = x[v] + t * direction[v];
        next = energy(trial, eps, next_gradient);
        if (next <= value + 1e-4 * t * slope) break;
      }
      if (!(next < value)) {
        energy(x, eps, none);  // min_det_ of the point it stays at, not of the trial refused
        break;
      }
      history.push(x, trial, gradient, next_gradient);
      x.swap(trial);
      gradient.swap(next_gradient);
      value = next;
    }
    return steps;
  }

 private:
  static double dot(const std::vector<double>& a, const std::vector<double>& b) { return LbfgsHistory::dot(a, b); }
  static double norm(const std::vector<double>& a) { return std::sqrt(dot(a, a)); }
  // The steepest descent step -scale * gradient, moving no coordinate further than `longest`.
  static double steepest_scale(const std::vector<double>& gradient, double longest) {
    double largest = 0.0;
    for (double g : gradient) largest = std::max(largest, std::abs(g));
    return largest > longest ? longest / largest : 1.0;
  }

  std::vector<ActiveFace> faces_;
  double theta_;
  double min_det_ = 0.0;
};

}  // namespace

UntanglingReport untangle_foldovers(std::span<const std::array<std::uint32_t, 3>> faces,
                                    std::span<const std::array<Vec2, 3>> rest, const std::vector<bool>& movable,
                                    std::vector<Vec2>& uv, const UntanglingOptions& options) {
  UntanglingReport report;
  std::vector<std::uint32_t> unknown_of(uv.size(), fixed_corner);
  std::vector<std::uint32_t> vertex_of;
  for (std::size_t v = 0; v < uv.size(); ++v) {
    if (movable[v]) unknown_of[v] = static_cast<std::uint32_t>(vertex_of.size()), vertex_of.push_back(static_cast<std::uint32_t>(v));
  }
  std::vector<ActiveFace> active;
  double edge_length = 0.0;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& face = faces[f];
    if (!movable[face[0]] && !movable[face[1]] && !movable[face[2]]) continue;
    active.push_back(active_face(face, rest[f], unknown_of, uv));
    edge_length += distance(rest[f][0], rest[f][1]);
  }
  if (active.empty()) {
    report.untangled = true;
    report.min_det = std::numeric_limits<double>::infinity();
    return report;
  }
  // The first step of each minimisation, along the gradient, moves no coordinate further than a tenth
  // of a mean edge.
  const double longest_first_step = 0.1 * edge_length / static_cast<double>(active.size());
  Untangler untangler(std::move(active), options.area_weight);
  std::vector<double> x(2 * vertex_of.size());
  for (std::size_t i = 0; i < vertex_of.size(); ++i) x[2 * i] = uv[vertex_of[i]][0], x[2 * i + 1] = uv[vertex_of[i]][1];
  std::vector<double> none;
  untangler.energy(x, 1.0, none);  // for the least det J of the start, which sets the first eps
  // The paper's schedule (its reference code): eps0 halved every tenth round, and while faces are
  // flipped eps = sqrt(eps0^2 + 0.04 min_det^2), so that the barrier never sits between them and det > 0.
  double eps0 = 1e-3, previous = std::numeric_limits<double>::infinity();
  double best_tangled = -std::numeric_limits<double>::infinity();
  int stalled = 0, tangled_rounds = 0;
  for (; report.rounds < options.max_rounds; ++report.rounds) {
    if (report.rounds > 0 && report.rounds % 10 == 0 && eps0 > 1e-10) eps0 /= 2;
    const double min_det = untangler.min_det();
    const double eps = min_det > 0 ? eps0 : std::sqrt(eps0 * eps0 + 0.04 * min_det * min_det);
    double value = 0.0;
    report.steps += untangler.minimise(x, eps, options.max_steps_per_round, longest_first_step, value);
    if (untangler.min_det() <= 0) {
      // Held vertices can make the fold impossible to open; then the least det J stops rising, or
      // creeps up by too little to matter.
      stalled = untangler.min_det() > best_tangled ? 0 : stalled + 1;
      best_tangled = std::max(best_tangled, untangler.min_det());
      if (stalled == options.max_stalled_rounds || ++tangled_rounds == options.max_tangled_rounds) {
        ++report.rounds;
        break;
      }
      continue;
    }
    // Energies of different eps are compared, as the paper does: once nothing is flipped eps stays
    // put for ten rounds at a time, and a round that barely lowers the energy ends the search.
    const bool settled = std::abs(previous - value) < options.relative_tolerance * value;
    previous = value;
    if (settled) {
      ++report.rounds;
      break;
    }
  }
  report.min_det = untangler.min_det();
  report.untangled = report.min_det > 0;
  for (std::size_t i = 0; i < vertex_of.size(); ++i) uv[vertex_of[i]] = {x[2 * i], x[2 * i + 1]};
  return report;
}

}  // namespace flatcut
