#include "core/algorithms/planar_solver.h"

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

namespace flatcut {

struct PlanarSolver::Factor {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
};

PlanarSolver::PlanarSolver(std::size_t n, std::span<const Entry> entries) : factor_(std::make_unique<Factor>()) {
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(entries.size());
  for (const Entry& e : entries) triplets.emplace_back(static_cast<int>(e.row), static_cast<int>(e.col), e.value);
  Eigen::SparseMatrix<double> matrix(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  matrix.setFromTriplets(triplets.begin(), triplets.end());
  factor_->ldlt.compute(matrix);
  ok_ = n == 0 || factor_->ldlt.info() == Eigen::Success;
  permuted_.resize(n);
}

PlanarSolver::~PlanarSolver() = default;
PlanarSolver::PlanarSolver(PlanarSolver&&) noexcept = default;
PlanarSolver& PlanarSolver::operator=(PlanarSolver&&) noexcept = default;

void PlanarSolver::solve_in_place(std::span<Vec2> x) {
  const std::size_t n = permuted_.size();
  if (n == 0) return;
  const auto& ldlt = factor_->ldlt;
  // A = P^T L D L^T P with L unit lower triangular, its strictly lower part stored by columns.
  const auto& lower = ldlt.matrixL().nestedExpression();
  const int* column_start = lower.outerIndexPtr();
  const int* row = lower.innerIndexPtr();
  const double* value = lower.valuePtr();
  const auto diagonal = ldlt.vectorD();
  const auto& order = ldlt.permutationP().indices();
  for (std::size_t i = 0; i < n; ++i) permuted_[static_cast<std::size_t>(order[static_cast<Eigen::Index>(i)])] = x[i];
  Vec2* y = permuted_.data();
  for (std::size_t j = 0; j < n; ++j) {  // L y' = y
    const Vec2 yj = y[j];
    for (int p = column_start[j]; p < column_start[j + 1]; ++p) {
      Vec2& yi = y[row[p]];
      yi[0] -= value[p] * yj[0];
      yi[1] -= value[p] * yj[1];
    }
  }
  for (std::size_t j = 0; j < n; ++j) {  // D y' = y
    const double d = diagonal[static_cast<Eigen::Index>(j)];
    y[j][0] /= d;
    y[j][1] /= d;
  }
  for (std::size_t j = n; j-- > 0;) {  // L^T y' = y
    Vec2 yj = y[j];
    for (int p = column_start[j]; p < column_start[j + 1]; ++p) {
      const Vec2& yi = y[row[p]];
      yj[0] -= value[p] * yi[0];
      yj[1] -= value[p] * yi[1];
    }
    y[j] = yj;
  }
  for (std::size_t i = 0; i < n; ++i) x[i] = permuted_[static_cast<std::size_t>(order[static_cast<Eigen::Index>(i)])];
}

}  // namespace flatcut
