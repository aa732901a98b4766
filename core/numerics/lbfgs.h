// Limited-memory BFGS: the history of the last steps and the two-loop recursion that applies the
// inverse Hessian they define (Nocedal and Wright, Numerical Optimization, algorithms 7.4 and 7.5).
// The line search and the stop are the caller's, since each minimisation has its own: the spring
// relaxation keeps shapes and pins a vertex (flatten/spring_relaxation), the untangling steps through
// a barrier (flatten/foldover_untangling). Both call this one recursion.
#pragma once

#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

namespace flatcut {

class LbfgsHistory {
 public:
  // unknowns: the length of every vector; memory: the pairs kept (the oldest goes first);
  // min_curvature_ratio: a pair is kept only if s.y > ratio |s| |y| (0: s.y > 0).
  LbfgsHistory(std::size_t unknowns, std::size_t memory, double min_curvature_ratio = 0.0)
      : s_(memory, std::vector<double>(unknowns)), y_(memory, std::vector<double>(unknowns)), rho_(memory),
        alpha_(memory), min_curvature_ratio_(min_curvature_ratio) {}

  bool empty() const { return stored_ == 0; }
  void clear() { stored_ = 0; }

  // Adds the step x -> x_next with its gradients g -> g_next, if the function curves up along it
  // (else the history stays as it was).
  void push(std::span<const double> x, std::span<const double> x_next, std::span<const double> g,
            std::span<const double> g_next) {
    const std::size_t slot = stored_ == 0 ? 0 : (newest_ + 1) % s_.size();
    std::vector<double>& s = spare_s_;
    std::vector<double>& y = spare_y_;
    s.resize(x.size());
    y.resize(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) s[i] = x_next[i] - x[i], y[i] = g_next[i] - g[i];
    const double sy = dot(s, y);
    const double floor = min_curvature_ratio_ > 0 ? min_curvature_ratio_ * std::sqrt(dot(s, s)) * std::sqrt(dot(y, y)) : 0.0;
    if (!(sy > floor)) return;
    s_[slot].swap(s);
    y_[slot].swap(y);
    rho_[slot] = 1.0 / sy;
    newest_ = slot;
    if (stored_ < s_.size()) ++stored_;
  }

  // q <- H q: the first loop over the pairs newest to oldest, `initial(q)` applying the initial inverse
  // Hessian H0 to q in place, the second loop oldest to newest.
  template <typename Initial>
  void apply_inverse_hessian(std::span<double> q, Initial&& initial) {
    const std::size_t memory = s_.size();
    for (std::size_t k = 0; k < stored_; ++k) {
      const std::size_t i = (newest_ + memory - k) % memory;
      alpha_[i] = rho_[i] * dot(s_[i], q);
      for (std::size_t v = 0; v < q.size(); ++v) q[v] -= alpha_[i] * y_[i][v];
    }
    initial(q);
    for (std::size_t k = stored_; k-- > 0;) {
      const std::size_t i = (newest_ + memory - k) % memory;
      const double beta = rho_[i] * dot(y_[i], q);
      for (std::size_t v = 0; v < q.size(); ++v) q[v] += s_[i][v] * (alpha_[i] - beta);
    }
  }

  // s.y / y.y of the newest pair: the usual scale of H0 = gamma I (Nocedal and Wright, eq. 7.20).
  double newest_scale() const { return dot(s_[newest_], y_[newest_]) / dot(y_[newest_], y_[newest_]); }

  static double dot(std::span<const double> a, std::span<const double> b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += a[i] * b[i];
    return sum;
  }

 private:
  std::vector<std::vector<double>> s_, y_;  // a ring of the last steps and gradient changes
  std::vector<double> rho_, alpha_;         // 1 / (s . y) per pair; the first loop's coefficients
  std::vector<double> spare_s_, spare_y_;   // the next pair, before it is known to be kept
  std::size_t stored_ = 0, newest_ = 0;
  double min_curvature_ratio_;
};

}  // namespace flatcut
