#include "core/flatten/symmetric_dirichlet.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/flatten/face_frame.h"
#include "core/flatten/scaffold.h"

namespace flatcut {
namespace {

using Mat2 = std::array<double, 4>;  // row-major 2x2

Mat2 jacobian(const FaceFrame& frame, const std::array<std::uint32_t, 3>& face, const std::vector<Vec2>& uv) {
  Mat2 j = {0, 0, 0, 0};
  for (std::size_t k = 0; k < 3; ++k) {
    for (std::size_t s = 0; s < 2; ++s) {
      for (std::size_t c = 0; c < 2; ++c) j[2 * s + c] += uv[face[k]][s] * frame.gradient[k][c];
    }
  }
  return j;
}

// Closed-form SVD of a 2x2 matrix with positive determinant: J = rot(phi) diag(s1, s2) rot(theta).
struct Svd2 {
  double s1, s2, phi, theta;
};

Svd2 svd(const Mat2& j) {
  const double e = (j[0] + j[3]) / 2, f = (j[0] - j[3]) / 2, g = (j[2] + j[1]) / 2, h = (j[2] - j[1]) / 2;
  const double q = std::hypot(e, h), r = std::hypot(f, g);
  const double a1 = std::atan2(g, f), a2 = std::atan2(h, e);
  return {q + r, q - r, (a2 + a1) / 2, (a2 - a1) / 2};
}

double face_energy(const FaceFrame& frame, const Mat2& j) {
  const double det = j[0] * j[3] - j[1] * j[2];
  if (!(det > 0)) return std::numeric_limits<double>::infinity();
  const double frobenius = j[0] * j[0] + j[1] * j[1] + j[2] * j[2] + j[3] * j[3];
  return frame.area * (frobenius + frobenius / (det * det));  // |J^-1|^2 = |J|^2 / det^2 in 2D
}

double total_energy(std::span<const std::array<std::uint32_t, 3>> faces, const std::vector<FaceFrame>& frames,
                    const std::vector<Vec2>& uv) {
  double total = 0.0;
  for (std::size_t f = 0; f < faces.size(); ++f) total += face_energy(frames[f], jacobian(frames[f], faces[f], uv));
  return total;
}

// One face's part of SLIM's reweighted least-squares step: its 6 x 6 block of the system (unknowns
// 2k + s for corner k, coordinate s) and of the right-hand side.
struct SlimTerms {
  std::array<double, 36> hessian;
  std::array<double, 6> rhs;
};

SlimTerms slim_terms(const FaceFrame& frame, const std::array<std::uint32_t, 3>& face, const std::vector<Vec2>& uv) {
  const Svd2 d = svd(jacobian(frame, face, uv));
  // SLIM's weights for this energy: W^2 = U diag(w_i^2) U^T with w^2 = (s - s^-3) / (s - 1), which
  // simplifies to (s + 1)(s^2 + 1) / s^3; the proxy target is the closest rotation U V^T.
  const double w1 = (d.s1 + 1) * (d.s1 * d.s1 + 1) / (d.s1 * d.s1 * d.s1);
  const double w2 = (d.s2 + 1) * (d.s2 * d.s2 + 1) / (d.s2 * d.s2 * d.s2);
  const double cu = std::cos(d.phi), su = std::sin(d.phi);
  const Mat2 w = {w1 * cu * cu + w2 * su * su, (w1 - w2) * cu * su, (w1 - w2) * cu * su, w1 * su * su + w2 * cu * cu};
  const double angle = d.phi + d.theta, cr = std::cos(angle), sr = std::sin(angle);
  const Mat2 rotation = {cr, -sr, sr, cr};
  const Mat2 target = {w[0] * rotation[0] + w[1] * rotation[2], w[0] * rotation[1] + w[1] * rotation[3],
                       w[2] * rotation[0] + w[3] * rotation[2], w[2] * rotation[1] + w[3] * rotation[3]};  // W^2 R
  // The face's term A |W (J - R)|^2: Hessian A (W^2 (x) G G^T), right-hand side A W^2 R G^T.
  SlimTerms terms;
  for (std::size_t a = 0; a < 6; ++a) {
    const std::size_t k = a / 2, s = a % 2;
    terms.rhs[a] = frame.area * (target[2 * s] * frame.gradient[k][0] + target[2 * s + 1] * frame.gradient[k][1]);
    for (std::size_t b = 0; b < 6; ++b) {
      const std::size_t k2 = b / 2, s2 = b % 2;
      const double gg = frame.gradient[k][0] * frame.gradient[k2][0] + frame.gradient[k][1] * frame.gradient[k2][1];
      terms.hessian[6 * a + b] = frame.area * w[2 * s + s2] * gg;
    }
  }
  return terms;
}

// The largest step along `direction` before some face's area reaches 0 (infinity if none would).
double step_to_first_collapse(std::span<const std::array<std::uint32_t, 3>> faces, const std::vector<Vec2>& uv,
                              const Eigen::VectorXd& direction) {
  double limit = std::numeric_limits<double>::infinity();
  for (const auto& face : faces) {
    const Vec2 &p0 = uv[face[0]], &p1 = uv[face[1]], &p2 = uv[face[2]];
    const auto d = [&](std::uint32_t v, int s) { return direction[2 * static_cast<Eigen::Index>(v) + s]; };
    const double ex = p1[0] - p0[0], ey = p1[1] - p0[1], fx = p2[0] - p0[0], fy = p2[1] - p0[1];
    const double dex = d(face[1], 0) - d(face[0], 0), dey = d(face[1], 1) - d(face[0], 1);
    const double dfx = d(face[2], 0) - d(face[0], 0), dfy = d(face[2], 1) - d(face[0], 1);
    // Twice the area along the step: a t^2 + b t + c, c > 0.
    const double a = dex * dfy - dey * dfx, b = ex * dfy + dex * fy - ey * dfx - dey * fx, c = ex * fy - ey * fx;
    double root = std::numeric_limits<double>::infinity();
    if (std::abs(a) < 1e-300) {
      if (b < 0) root = -c / b;
    } else {
      const double discriminant = b * b - 4 * a * c;
      if (discriminant >= 0) {
        const double sq = std::sqrt(discriminant);
        // Stable roots; the smallest positive one counts.
        const double q = -0.5 * (b + std::copysign(sq, b));
        for (const double t : {q / a, c / q}) {
          if (t > 0) root = std::min(root, t);
        }
      }
    }
    limit = std::min(limit, root);
  }
  return limit;
}

// One SLIM step over `faces` (frames: their rest frames, areas as weights) from `uv`, the vertices from
// `held_from` on held where they are: the trial layout after the line search, which lowers the energy
// and lets no face's area reach 0, or nothing if no step lowers it (or the system cannot be solved).
struct SlimStep {
  std::vector<Vec2> uv;
  double before = 0.0, after = 0.0;
  double fraction = 0.0;  // of the full step taken
};

using Factor = Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower>;

// `analysed`: a factor whose ordering is kept for the next step over the same faces (the system's
// pattern is theirs); none: ordered afresh.
std::optional<SlimStep> slim_step(std::span<const std::array<std::uint32_t, 3>> faces, const std::vector<FaceFrame>& frames,
                                  const std::vector<Vec2>& uv, std::size_t held_from, bool& solver_failed,
                                  std::optional<Factor>* analysed = nullptr) {
  const auto variable = [](std::size_t v, std::size_t s) { return static_cast<Eigen::Index>(2 * v + s); };
  const auto size = static_cast<Eigen::Index>(2 * uv.size());
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(15 * faces.size() + static_cast<std::size_t>(size));
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(size), position(size);
  std::vector<double> diagonal(static_cast<std::size_t>(size), 0.0);
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const SlimTerms terms = slim_terms(frames[f], faces[f], uv);
    for (std::size_t a = 0; a < 6; ++a) {
      const Eigen::Index row = variable(faces[f][a / 2], a % 2);
      rhs[row] += terms.rhs[a];
      for (std::size_t b = 0; b < 6; ++b) {
        const Eigen::Index col = variable(faces[f][b / 2], b % 2);
        if (row > col) triplets.emplace_back(row, col, terms.hessian[6 * a + b]);
        if (row == col) diagonal[static_cast<std::size_t>(row)] += terms.hessian[6 * a + b];
      }
    }
  }
  // A small pull towards the current layout (the energy does not see translations); held vertices
  // pulled so hard that they stay.
  const double largest = *std::max_element(diagonal.begin(), diagonal.end());
  for (Eigen::Index i = 0; i < size; ++i) {
    const double pull = static_cast<std::size_t>(i) < 2 * held_from ? 1e-9 * largest : 1e6 * largest;
    position[i] = uv[static_cast<std::size_t>(i / 2)][static_cast<std::size_t>(i % 2)];
    triplets.emplace_back(i, i, diagonal[static_cast<std::size_t>(i)] + pull);
    rhs[i] += pull * position[i];
  }
  Eigen::SparseMatrix<double> system(size, size);
  system.setFromTriplets(triplets.begin(), triplets.end());
  std::optional<Factor> fresh;
  std::optional<Factor>& factor = analysed != nullptr ? *analysed : fresh;
  if (!factor) {
    factor.emplace();
    factor->analyzePattern(system);
  }
  factor->factorize(system);
  const Factor& solver = *factor;
  if (solver.info() != Eigen::Success) {
    solver_failed = true;
    return std::nullopt;
  }
  Eigen::VectorXd direction = solver.solve(rhs) - position;
  direction.tail(size - static_cast<Eigen::Index>(2 * held_from)).setZero();
  SlimStep step;
  step.before = total_energy(faces, frames, uv);
  step.uv.resize(uv.size());
  for (step.fraction = std::min(1.0, 0.9 * step_to_first_collapse(faces, uv, direction)); step.fraction > 1e-12; step.fraction /= 2) {
    for (std::size_t v = 0; v < uv.size(); ++v) {
      step.uv[v] = {uv[v][0] + step.fraction * direction[variable(v, 0)], uv[v][1] + step.fraction * direction[variable(v, 1)]};
    }
    step.after = total_energy(faces, frames, step.uv);
    if (step.after < step.before) return step;
  }
  return std::nullopt;
}

}  // namespace

SymmetricDirichletReport minimise_symmetric_dirichlet(std::span<const std::array<std::uint32_t, 3>> faces,
                                                      std::span<const std::array<Vec2, 3>> rest, std::vector<Vec2>& uv,
                                                      const SymmetricDirichletOptions& options) {
  SymmetricDirichletReport report;
  std::vector<FaceFrame> frames;
  frames.reserve(faces.size());
  for (const auto& corners : rest) frames.push_back(frame_of(corners));
  double current = total_energy(faces, frames, uv);
  report.initial_energy = report.final_energy = current;
  if (faces.empty() || !std::isfinite(current)) return report;

  // Variables 2v + s (s: coordinate). Each face couples its three vertices in both coordinates; only
  // the lower triangle is stored, which is what the factorisation reads.
  const auto size = static_cast<Eigen::Index>(2 * uv.size());
  std::vector<Eigen::Triplet<double>> triplets;
  for (Eigen::Index i = 0; i < size; ++i) triplets.emplace_back(i, i, 0.0);
  const auto variable = [](std::uint32_t v, std::size_t s) { return 2 * static_cast<Eigen::Index>(v) + static_cast<Eigen::Index>(s); };
  for (const auto& face : faces) {
    for (std::size_t a = 0; a < 6; ++a) {
      for (std::size_t b = 0; b < 6; ++b) {
        const Eigen::Index row = variable(face[a / 2], a % 2), col = variable(face[b / 2], b % 2);
        if (row >= col) triplets.emplace_back(row, col, 0.0);
      }
    }
  }
  Eigen::SparseMatrix<double> system(size, size);
  system.setFromTriplets(triplets.begin(), triplets.end());
  // Per face, where each of its 36 entries (lower ones only) lives among the matrix's values.
  std::vector<std::array<double*, 36>> slots(faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) {
    for (std::size_t a = 0; a < 6; ++a) {
      for (std::size_t b = 0; b < 6; ++b) {
        const Eigen::Index row = variable(faces[f][a / 2], a % 2), col = variable(faces[f][b / 2], b % 2);
        slots[f][6 * a + b] = row >= col ? &system.coeffRef(row, col) : nullptr;
      }
    }
  }
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  solver.analyzePattern(system);
  Eigen::VectorXd rhs(size), position(size);

  while (report.iterations < options.max_iterations) {
    ++report.iterations;
    std::fill(system.valuePtr(), system.valuePtr() + system.nonZeros(), 0.0);
    rhs.setZero();
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const SlimTerms terms = slim_terms(frames[f], faces[f], uv);
      for (std::size_t a = 0; a < 6; ++a) {
        rhs[variable(faces[f][a / 2], a % 2)] += terms.rhs[a];
        for (std::size_t b = 0; b < 6; ++b) {
          if (slots[f][6 * a + b] != nullptr) *slots[f][6 * a + b] += terms.hessian[6 * a + b];
        }
      }
    }
    // A small pull towards the current layout: the energy does not see translations.
    double largest = 0.0;
    for (Eigen::Index i = 0; i < size; ++i) largest = std::max(largest, system.coeff(i, i));
    const double pull = 1e-9 * largest;
    for (Eigen::Index i = 0; i < size; ++i) {
      system.coeffRef(i, i) += pull;
      position[i] = uv[static_cast<std::size_t>(i / 2)][static_cast<std::size_t>(i % 2)];
    }
    rhs += pull * position;
    solver.factorize(system);
    if (solver.info() != Eigen::Success) {
      report.solver_failed = true;
      break;
    }
    const Eigen::VectorXd direction = solver.solve(rhs) - position;
    double fraction = std::min(1.0, 0.9 * step_to_first_collapse(faces, uv, direction));
    std::vector<Vec2> trial(uv.size());
    double next = current;
    for (; fraction > 1e-12; fraction /= 2) {
      for (std::size_t v = 0; v < uv.size(); ++v) {
        trial[v] = {uv[v][0] + fraction * direction[variable(static_cast<std::uint32_t>(v), 0)],
                    uv[v][1] + fraction * direction[variable(static_cast<std::uint32_t>(v), 1)]};
      }
      next = total_energy(faces, frames, trial);
      if (next < current) break;
    }
    if (!(next < current)) {
      report.converged = true;
      break;
    }
    const double decrease = (current - next) / current;
    uv.swap(trial);
    current = next;
    if (decrease < options.relative_tolerance) {
      report.converged = true;
      break;
    }
  }
  report.final_energy = current;
  return report;
}

SymmetricDirichletReport minimise_symmetric_dirichlet_bijective(std::span<const std::array<std::uint32_t, 3>> faces,
                                                                std::span<const std::array<Vec2, 3>> rest,
                                                                std::span<const std::uint32_t> outline, std::vector<Vec2>& uv,
                                                                const SymmetricDirichletOptions& options) {
  SymmetricDirichletReport report;
  std::vector<FaceFrame> frames;
  frames.reserve(faces.size());
  double piece_area = 0.0;
  for (const auto& corners : rest) {
    frames.push_back(frame_of(corners));
    piece_area += frames.back().area;
  }
  report.initial_energy = report.final_energy = total_energy(faces, frames, uv);
  if (faces.empty() || !std::isfinite(report.initial_energy)) return report;
  // A point inside the piece: its first face's centroid.
  const auto inside = [&](const std::vector<Vec2>& layout) {
    const auto& f = faces.front();
    return Vec2{(layout[f[0]][0] + layout[f[1]][0] + layout[f[2]][0]) / 3, (layout[f[0]][1] + layout[f[1]][1] + layout[f[2]][1]) / 3};
  };
  if (!outline_is_simple(uv, outline)) {
    report.outline_crossed = true;
    return report;
  }
  std::optional<Scaffold> scaffold;
  std::optional<Factor> piece_factor;  // the piece's own steps all have one pattern
  while (report.iterations < options.max_iterations) {
    ++report.iterations;
    // First the piece's own step, kept if its outline stays simple: far from contact the scaffold
    // only holds the steps back. Where that step would lay the piece over itself, the step with the
    // scaffold.
    std::optional<SlimStep> step = slim_step(faces, frames, uv, uv.size(), report.solver_failed, &piece_factor);
    if (step && !outline_is_simple(step->uv, outline)) step.reset();
    if (!step && !report.solver_failed) {
      scaffold = scaffold_around(uv, outline, inside(uv));
      if (!scaffold) break;
      // Jiang et al.'s scaffold energy: each scaffold triangle at rest as it is now (one under a
      // quarter of the shortest outline edge's square as an equilateral triangle of that area, so that
      // slivers do not stall the steps), all of equal weight, a hundredth of the piece's distortion in
      // all, so that the scaffold gives way as the piece comes to rest.
      std::vector<Vec2> all = uv;
      all.insert(all.end(), scaffold->points.begin(), scaffold->points.end());
      std::vector<std::array<std::uint32_t, 3>> all_faces(faces.begin(), faces.end());
      all_faces.insert(all_faces.end(), scaffold->faces.begin(), scaffold->faces.end());
      double shortest = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < outline.size(); ++i) {
        shortest = std::min(shortest, distance(uv[outline[i]], uv[outline[(i + 1) % outline.size()]]));
      }
      const double small_area = shortest * shortest / 4;
      const double distortion = std::max(report.final_energy / piece_area - 4.0, 1e-6);
      const double weight = piece_area * distortion / (100.0 * static_cast<double>(scaffold->faces.size()));
      std::vector<FaceFrame> all_frames = frames;
      for (const auto& face : scaffold->faces) {
        std::array<Vec2, 3> corners = {all[face[0]], all[face[1]], all[face[2]]};
        if (0.5 * doubled_signed_area(corners[0], corners[1], corners[2]) < small_area) {
          const double side = std::sqrt(4 * small_area / std::sqrt(3.0));
          corners = {Vec2{0, 0}, Vec2{side, 0}, Vec2{side / 2, side * std::sqrt(3.0) / 2}};
        }
        FaceFrame frame = frame_of(corners);
        frame.area = weight;
        all_frames.push_back(frame);
      }
      step = slim_step(all_faces, all_frames, all, uv.size() + scaffold->steiner_points, report.solver_failed);
      if (step) {
        step->uv.resize(uv.size());
        // No scaffold triangle turned over, so the outline is still simple; should rounding say
        // otherwise, the step is not taken.
        if (!outline_is_simple(step->uv, outline)) break;
      }
    }
    if (!step) {
      report.converged = !report.solver_failed;
      break;
    }
    uv.swap(step->uv);
    report.final_energy = total_energy(faces, frames, uv);
    // A step the collapse bound cut short is no sign of a minimum.
    if ((step->before - step->after) / step->before < options.relative_tolerance && step->fraction >= 0.5) {
      report.converged = true;
      break;
    }
  }
  return report;
}

}  // namespace flatcut
