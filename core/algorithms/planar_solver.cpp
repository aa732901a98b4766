#include "core/algorithms/planar_solver.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <dlfcn.h>

#include <mutex>

namespace flatcut {
namespace {

// From this many unknowns on, CHOLMOD's supernodal factorisation (dense blocks on BLAS) beats Eigen's
// simplicial one. Measured on the whole flatten job of the subdivided hemisphere, everything
// factorised one way or the other: 29k unknowns 1.5-1.8 s simplicial against 2.3-2.8 s supernodal,
// 115k unknowns 10.9 against 10.5 s, 460k unknowns 96-125 against 62 s.
constexpr std::size_t supernodal_from = 200000;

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

}  // namespace

struct PlanarSolver::Factor {
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> simplicial;  // below supernodal_from unknowns
  std::unique_ptr<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>>> supernodal;  // from it on
};

PlanarSolver::PlanarSolver(std::size_t n, std::span<const Entry> entries) : factor_(std::make_unique<Factor>()) {
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(entries.size());
  for (const Entry& e : entries) triplets.emplace_back(static_cast<int>(e.row), static_cast<int>(e.col), e.value);
  Eigen::SparseMatrix<double> matrix(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  matrix.setFromTriplets(triplets.begin(), triplets.end());
  if (n >= supernodal_from) {
    keep_solver_on_the_calling_thread();
    factor_->supernodal = std::make_unique<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>>>();
    factor_->supernodal->cholmod().print = 0;  // a refusal is ok() == false, not a line on stderr
    factor_->supernodal->compute(matrix);
    ok_ = factor_->supernodal->info() == Eigen::Success;
  } else {
    factor_->simplicial.compute(matrix);
    ok_ = n == 0 || factor_->simplicial.info() == Eigen::Success;
  }
  permuted_.resize(n);
}

PlanarSolver::~PlanarSolver() = default;
PlanarSolver::PlanarSolver(PlanarSolver&&) noexcept = default;
PlanarSolver& PlanarSolver::operator=(PlanarSolver&&) noexcept = default;

void PlanarSolver::solve_in_place(std::span<Vec2> x) {
  const std::size_t n = permuted_.size();
  if (n == 0) return;
  if (factor_->supernodal) {
    // CHOLMOD solves both columns in one pass over its factor.
    static_assert(sizeof(Vec2) == 2 * sizeof(double));
    using Rows = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;
    Eigen::Map<Rows> rows(x[0].data(), static_cast<Eigen::Index>(n), 2);
    const Eigen::MatrixX2d solution = factor_->supernodal->solve(Eigen::MatrixX2d(rows));
    rows = solution;
    return;
  }
  const auto& ldlt = factor_->simplicial;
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
