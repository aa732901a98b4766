#include "core/algorithms/planar_solver.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <mutex>
#include <numeric>

namespace flatcut {
namespace {

// From this many unknowns on, CHOLMOD factorises (supernodal where the factor is dense enough to pay
// for it, by CHOLMOD's own flops-per-entry rule), below it Eigen's simplicial factorisation: whole
// flatten jobs, back to back, with CHOLMOD from 30,000 against from 200,000: hemisphere 230k 11.0
// against 13.4 s, turbineblade 29.6 against 35.2 s, 921.6k even; from 5,000 the camelhead (11k) and
// beetle (19k) took 15-25 % longer, their pieces' factors being too sparse for CHOLMOD's set-up.
constexpr std::size_t cholmod_from = 30000;

// CHOLMOD's allocations, its supernodal factor's the largest, with advise_huge_pages() on each.
void* cholmod_malloc(std::size_t bytes) {
  void* block = std::malloc(bytes);
  if (block != nullptr) advise_huge_pages(block, bytes);
  return block;
}
void* cholmod_calloc(std::size_t count, std::size_t size) {
  void* block = std::calloc(count, size);
  if (block != nullptr) advise_huge_pages(block, count * size);
  return block;
}
void* cholmod_realloc(void* old, std::size_t bytes) {
  void* block = std::realloc(old, bytes);
  if (block != nullptr) advise_huge_pages(block, bytes);
  return block;
}

// Once, before the first factorisation by CHOLMOD. A job runs on one worker thread, beside the others:
// the solver must not start threads of its own. CHOLMOD runs some loops on OpenMP threads and OpenBLAS
// its dense blocks on pthreads; whichever of them the process has loaded is told to stay on the
// calling thread (looked up by name, so that another BLAS, or a CHOLMOD built without OpenMP, works as
// well). And CHOLMOD allocates through SuiteSparse's function pointers, set to the ones above.
void set_up_cholmod() {
  static std::once_flag once;
  std::call_once(once, [] {
    using SetInt = void (*)(int);
    if (void* set = dlsym(RTLD_DEFAULT, "omp_set_max_active_levels")) reinterpret_cast<SetInt>(set)(0);  // no parallel region
    if (void* set = dlsym(RTLD_DEFAULT, "openblas_set_num_threads")) reinterpret_cast<SetInt>(set)(1);
    SuiteSparse_config.malloc_func = cholmod_malloc;
    SuiteSparse_config.calloc_func = cholmod_calloc;
    SuiteSparse_config.realloc_func = cholmod_realloc;
    SuiteSparse_config.free_func = std::free;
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

// One column of a CHOLMOD factor: its pivot entry, then `below` entries under it.
struct FactorColumn {
  double pivot;
  const int* rows;
  const double* values;
  int below;
};

// The columns of a CHOLMOD factor as a unit lower triangular L and a diagonal D, without the zeros
// that supernodes carry. From L L^T (is_ll), D is the squared pivots and each column is divided by its
// pivot. Counted first, so that each array is written once, at its final size.
void copy_columns(const std::vector<FactorColumn>& columns, bool is_ll, PlanarSolver::Factor& factor) {
  const std::size_t n = columns.size();
  factor.column_start.assign(n + 1, 0);
  for (std::size_t j = 0; j < n; ++j) {
    const FactorColumn& c = columns[j];
    factor.column_start[j + 1] = static_cast<int>(std::count_if(c.values, c.values + c.below, [](double v) { return v != 0.0; }));
  }
  std::partial_sum(factor.column_start.begin(), factor.column_start.end(), factor.column_start.begin());
  factor.row.resize(static_cast<std::size_t>(factor.column_start[n]));
  factor.value.resize(factor.row.size());
  factor.diagonal.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const FactorColumn& c = columns[j];
    factor.diagonal[j] = is_ll ? c.pivot * c.pivot : c.pivot;
    const double scale = is_ll ? 1.0 / c.pivot : 1.0;
    auto out = static_cast<std::size_t>(factor.column_start[j]);
    for (int k = 0; k < c.below; ++k) {
      if (c.values[k] == 0.0) continue;
      factor.row[out] = c.rows[k];
      factor.value[out++] = c.values[k] * scale;
    }
  }
}

// A supernodal factor's columns: supernode s holds columns super[s] .. super[s + 1] - 1 of L L^T as
// one dense block by columns, its rows s[pi[s]] .. (the columns' own rows first), from x[px[s]] on.
std::vector<FactorColumn> supernodal_columns(const cholmod_factor& factor) {
  const int* super = static_cast<const int*>(factor.super);
  const int* pi = static_cast<const int*>(factor.pi);
  const int* px = static_cast<const int*>(factor.px);
  const int* rows = static_cast<const int*>(factor.s);
  const double* x = static_cast<const double*>(factor.x);
  std::vector<FactorColumn> columns(factor.n);
  for (std::size_t s = 0; s < factor.nsuper; ++s) {
    const int height = pi[s + 1] - pi[s];
    for (int j = super[s]; j < super[s + 1]; ++j) {
      const int own = j - super[s];  // the pivot's place in its column
      const double* column = x + px[s] + static_cast<std::ptrdiff_t>(own) * height;
      columns[static_cast<std::size_t>(j)] = {column[own], rows + pi[s] + own + 1, column + own + 1, height - own - 1};
    }
  }
  return columns;
}

// A simplicial factor's columns, packed L D L^T (each column's pivot first).
std::vector<FactorColumn> simplicial_columns(const cholmod_factor& factor) {
  const int* start = static_cast<const int*>(factor.p);
  const int* rows = static_cast<const int*>(factor.i);
  const double* x = static_cast<const double*>(factor.x);
  std::vector<FactorColumn> columns(factor.n);
  for (std::size_t j = 0; j < factor.n; ++j) columns[j] = {x[start[j]], rows + start[j] + 1, x + start[j] + 1, start[j + 1] - start[j] - 1};
  return columns;
}

bool factorise_by_cholmod(Eigen::SparseMatrix<double>& matrix, PlanarSolver::Factor& factor) {
  set_up_cholmod();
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
  // Copied for the solve's own loop: CHOLMOD's supernodal solve calls BLAS once per supernode, which
  // made the flip-cut rounds' many solves slower than their factorisations. A supernodal factor is
  // read as it is: converting it to CHOLMOD's simplicial form first, and growing the copy entry by entry,
  // touched three times the factor's memory (on large meshes, a tenth of the job in page faults).
  if (cholmod.factor->is_super) {
    copy_columns(supernodal_columns(*cholmod.factor), true, factor);
  } else {
    // CHOLMOD's choice where supernodes would not pay; packed first, as simplicial_columns() reads it.
    if (!cholmod_change_factor(CHOLMOD_REAL, false, false, true, true, cholmod.factor, &cholmod.common)) return false;
    copy_columns(simplicial_columns(*cholmod.factor), false, factor);
  }
  const int* perm = static_cast<const int*>(cholmod.factor->Perm);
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
