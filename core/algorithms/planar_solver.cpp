#include "core/algorithms/planar_solver.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <dlfcn.h>

#include <mutex>

namespace flatcut {
namespace {

// From this many unknowns on, CHOLMOD factorises (supernodal where the factor is dense enough to pay
// for it, by CHOLMOD's own flops-per-entry rule), below it Eigen's simplicial factorisation: whole
// flatten jobs, back to back, with CHOLMOD from 30,000 against from 200,000: hemisphere 230k 11.0
// against 13.4 s, turbineblade 29.6 against 35.2 s, 921.6k even; from 5,000 the camelhead (11k) and
// beetle (19k) took 15-25 % longer, their pieces' factors being too sparse for CHOLMOD's set-up.
constexpr std::size_t cholmod_from = 30000;

// A job runs on one worker thread, beside the others: the solver must not start threads of its own.
// CHOLMOD runs some loops on OpenMP threads and OpenBLAS its dense blocks on pthreads; whichever of
// them the process has loaded is told to stay on the calling thread (looked up by name, so that
// another BLAS, or a CHOLMOD built without OpenMP, works as well).
void keep_solver_on_the_calling_thread() {
  static std::once_flag once;
  std::call_once(once, [] {
    using SetInt = void (*)(int);
    if (void* set = dlsym(RTLD_DEFAULT, "omp_set_max_active_levels")) reinterpret_cast<SetInt>(set)(0);  // no parallel region
    if (void* set = dlsym(RTLD_DEFAULT, "openblas_set_num_threads")) reinterpret_cast<SetInt>(set)(1);
  });
}

// CHOLMOD's workspace and factor, released on every path out.
struct Cholmod {
  cholmod_common common{};
  cholmod_factor* factor = nullptr;
  Cholmod() { cholmod_start(&common); }
  Cholmod(const Cholmod&) = delete;
  Cholmod& operator=(const Cholmod&) = delete;
  ~Cholmod() {
    cholmod_free_factor(&factor, &common);
    cholmod_finish(&common);
  }
};

bool factorise_by_eigen(const Eigen::SparseMatrix<double>& matrix, PlanarSolver::Factor& factor) {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(matrix);
  if (ldlt.info() != Eigen::Success) return false;
  // A = P^T L D L^T P with L unit lower triangular, its strictly lower part stored by columns.
  const auto& lower = ldlt.matrixL().nestedExpression();
  const auto n = static_cast<std::size_t>(matrix.rows());
  factor.column_start.assign(lower.outerIndexPtr(), lower.outerIndexPtr() + n + 1);
  factor.row.assign(lower.innerIndexPtr(), lower.innerIndexPtr() + lower.nonZeros());
  factor.value.assign(lower.valuePtr(), lower.valuePtr() + lower.nonZeros());
  const Eigen::VectorXd d = ldlt.vectorD();  // a copy, not a view
  factor.diagonal.assign(d.begin(), d.end());
  factor.pivot.resize(n);
  const auto& order = ldlt.permutationP().indices();
  for (std::size_t i = 0; i < n; ++i) factor.pivot[static_cast<std::size_t>(order[static_cast<Eigen::Index>(i)])] = static_cast<int>(i);
  return true;
}

bool factorise_by_cholmod(Eigen::SparseMatrix<double>& matrix, PlanarSolver::Factor& factor) {
  keep_solver_on_the_calling_thread();
  Cholmod cholmod;
  cholmod.common.print = 0;  // a refusal is ok() == false, not a line on stdout
  cholmod_sparse upper = Eigen::viewAsCholmod(Eigen::Ref<Eigen::SparseMatrix<double>>(matrix));
  upper.stype = 1;  // symmetric, read from its upper triangle
  const auto n = static_cast<std::size_t>(matrix.rows());
  cholmod.factor = cholmod_analyze(&upper, &cholmod.common);
  if (cholmod.factor == nullptr || !cholmod_factorize(&upper, cholmod.factor, &cholmod.common) ||
      cholmod.common.status != CHOLMOD_OK || cholmod.factor->minor != n) {
    return false;
  }
  // As a simplicial L D L^T packed by columns (each column's pivot first), copied without the zeros
  // that supernodes carry, for the solve's own loop: CHOLMOD's supernodal solve calls BLAS once per
  // supernode, which made the flip-cut rounds' many solves slower than their factorisations.
  if (!cholmod_change_factor(CHOLMOD_REAL, false, false, true, true, cholmod.factor, &cholmod.common)) return false;
  const int* start = static_cast<const int*>(cholmod.factor->p);
  const int* row = static_cast<const int*>(cholmod.factor->i);
  const double* value = static_cast<const double*>(cholmod.factor->x);
  const int* perm = static_cast<const int*>(cholmod.factor->Perm);
  factor.column_start.assign(1, 0);
  factor.diagonal.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    factor.diagonal[j] = value[start[j]];
    for (int p = start[j] + 1; p < start[j + 1]; ++p) {
      if (value[p] == 0.0) continue;
      factor.row.push_back(row[p]);
      factor.value.push_back(value[p]);
    }
    factor.column_start.push_back(static_cast<int>(factor.row.size()));
  }
  factor.pivot.assign(perm, perm + n);
  return true;
}

}  // namespace

PlanarSolver::PlanarSolver(std::size_t n, std::span<const Entry> entries) {
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(entries.size());
  for (const Entry& e : entries) triplets.emplace_back(static_cast<int>(e.row), static_cast<int>(e.col), e.value);
  Eigen::SparseMatrix<double> matrix(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  matrix.setFromTriplets(triplets.begin(), triplets.end());
  ok_ = n == 0 || (n < cholmod_from ? factorise_by_eigen(matrix, factor_) : factorise_by_cholmod(matrix, factor_));
  permuted_.resize(ok_ ? n : 0);
}

void PlanarSolver::solve_in_place(std::span<Vec2> x) {
  const std::size_t n = permuted_.size();
  const int* column_start = factor_.column_start.data();
  const int* row = factor_.row.data();
  const double* value = factor_.value.data();
  const int* pivot = factor_.pivot.data();
  const double* diagonal = factor_.diagonal.data();
  Vec2* y = permuted_.data();
  for (std::size_t k = 0; k < n; ++k) y[k] = x[static_cast<std::size_t>(pivot[k])];
  for (std::size_t j = 0; j < n; ++j) {  // L y' = y
    const Vec2 yj = y[j];
    for (int p = column_start[j]; p < column_start[j + 1]; ++p) {
      Vec2& yi = y[row[p]];
      yi[0] -= value[p] * yj[0];
      yi[1] -= value[p] * yj[1];
    }
  }
  for (std::size_t j = 0; j < n; ++j) {  // D y' = y
    y[j][0] /= diagonal[j];
    y[j][1] /= diagonal[j];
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
  for (std::size_t k = 0; k < n; ++k) x[static_cast<std::size_t>(pivot[k])] = y[k];
}

}  // namespace flatcut
