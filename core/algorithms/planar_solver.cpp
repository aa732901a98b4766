#include "core/algorithms/planar_solver.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <numeric>
#include <utility>

#include "core/algorithms/huge_pages.h"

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

// CHOLMOD's workspace and factor, released together.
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

}  // namespace

// The factor where the library left it, read by the solve's own loop: L's column k (k-th pivot) has
// `below` entries under its diagonal, values from values[value_start] in rows from rows[row_start]
// (a supernode's columns are one dense block whose rows are stored once for all of them). CHOLMOD's
// own supernodal solve calls BLAS once per supernode, which made the flip-cut rounds' many solves
// slower than their factorisations; copying the factor into one layout touched all of it again (on
// large meshes, a tenth of the job in page faults).
struct PlanarSolver::Factor {
  struct Column {
    int value_start, row_start, below;
  };
  bool is_ll = false;          // L L^T, L's diagonal in `diagonal`; else L D L^T, L unit, D in `diagonal`
  std::vector<Column> columns;
  std::vector<double> diagonal;
  std::vector<int> pivot;      // the unknown that the k-th pivot eliminates
  const int* rows = nullptr;
  const double* values = nullptr;
  // Whichever library holds the storage.
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> eigen;
  std::unique_ptr<Cholmod> cholmod;
};

namespace {

std::shared_ptr<PlanarSolver::Factor> factorise_by_eigen(const Eigen::SparseMatrix<double>& matrix) {
  auto factor = std::make_shared<PlanarSolver::Factor>();
  factor->eigen = std::make_unique<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>>(matrix);
  const auto& ldlt = *factor->eigen;
  if (ldlt.info() != Eigen::Success) return nullptr;
  // A = P^T L D L^T P with L unit lower triangular, its strictly lower part stored by columns.
  const auto& lower = ldlt.matrixL().nestedExpression();
  const auto n = static_cast<std::size_t>(matrix.rows());
  const int* start = lower.outerIndexPtr();
  factor->rows = lower.innerIndexPtr();
  factor->values = lower.valuePtr();
  factor->columns.resize(n);
  for (std::size_t j = 0; j < n; ++j) factor->columns[j] = {start[j], start[j], start[j + 1] - start[j]};
  const Eigen::VectorXd d = ldlt.vectorD();  // a copy, not a view: taken once
  factor->diagonal.assign(d.begin(), d.end());
  factor->pivot.resize(n);
  const auto& order = ldlt.permutationP().indices();
  for (std::size_t i = 0; i < n; ++i) factor->pivot[static_cast<std::size_t>(order[static_cast<Eigen::Index>(i)])] = static_cast<int>(i);
  return factor;
}

// Supernode s holds columns super[s] .. super[s + 1] - 1 of L L^T as one dense block by columns, its
// rows s[pi[s]] .. (the columns' own rows first), from x[px[s]] on.
void read_supernodes(const cholmod_factor& supernodal, PlanarSolver::Factor& factor) {
  const int* super = static_cast<const int*>(supernodal.super);
  const int* pi = static_cast<const int*>(supernodal.pi);
  const int* px = static_cast<const int*>(supernodal.px);
  factor.is_ll = true;
  factor.rows = static_cast<const int*>(supernodal.s);
  factor.values = static_cast<const double*>(supernodal.x);
  for (std::size_t s = 0; s < supernodal.nsuper; ++s) {
    const int height = pi[s + 1] - pi[s];
    for (int j = super[s]; j < super[s + 1]; ++j) {
      const int own = j - super[s];  // the pivot's place in its column
      const int column = px[s] + own * height;
      factor.diagonal[static_cast<std::size_t>(j)] = factor.values[column + own];
      factor.columns[static_cast<std::size_t>(j)] = {column + own + 1, pi[s] + own + 1, height - own - 1};
    }
  }
}

// A packed simplicial L D L^T: column j from p[j], its pivot first.
void read_simplicial(const cholmod_factor& simplicial, PlanarSolver::Factor& factor) {
  const int* start = static_cast<const int*>(simplicial.p);
  factor.rows = static_cast<const int*>(simplicial.i);
  factor.values = static_cast<const double*>(simplicial.x);
  for (std::size_t j = 0; j < simplicial.n; ++j) {
    factor.diagonal[j] = factor.values[start[j]];
    factor.columns[j] = {start[j] + 1, start[j] + 1, start[j + 1] - start[j] - 1};
  }
}

std::shared_ptr<PlanarSolver::Factor> factorise_by_cholmod(Eigen::SparseMatrix<double>& matrix) {
  set_up_cholmod();
  auto factor = std::make_shared<PlanarSolver::Factor>();
  factor->cholmod = std::make_unique<Cholmod>();
  Cholmod& cholmod = *factor->cholmod;
  cholmod.common.print = 0;  // a refusal is ok() == false, not a line on stdout
  cholmod_sparse lower = Eigen::viewAsCholmod(Eigen::Ref<Eigen::SparseMatrix<double>>(matrix));
  lower.stype = -1;  // symmetric, given by its lower triangle
  const auto n = static_cast<std::size_t>(matrix.rows());
  cholmod.factor = cholmod_analyze(&lower, &cholmod.common);
  if (cholmod.factor == nullptr || !cholmod_factorize(&lower, cholmod.factor, &cholmod.common) ||
      cholmod.common.status != CHOLMOD_OK || cholmod.factor->minor != n) {
    return nullptr;
  }
  factor->columns.resize(n);
  factor->diagonal.resize(n);
  if (cholmod.factor->is_super) {
    read_supernodes(*cholmod.factor, *factor);
  } else {
    // CHOLMOD's choice where supernodes would not pay; packed L D L^T first, as read_simplicial() reads it.
    if (!cholmod_change_factor(CHOLMOD_REAL, false, false, true, true, cholmod.factor, &cholmod.common)) return nullptr;
    read_simplicial(*cholmod.factor, *factor);
  }
  const int* perm = static_cast<const int*>(cholmod.factor->Perm);
  factor->pivot.assign(perm, perm + n);
  return factor;
}

// The three triangular passes on y (the right-hand side in pivot order). L L^T: L y' = y, L^T y = y',
// dividing by L's diagonal in each; L D L^T: the same with a unit L and a pass dividing by D between.
template <bool is_ll>
void solve_permuted(const PlanarSolver::Factor& factor, Vec2* y) {
  const std::size_t n = factor.columns.size();
  const PlanarSolver::Factor::Column* columns = factor.columns.data();
  const double* diagonal = factor.diagonal.data();
  const double* values = factor.values;
  const int* rows = factor.rows;
  for (std::size_t j = 0; j < n; ++j) {
    if constexpr (is_ll) y[j][0] /= diagonal[j], y[j][1] /= diagonal[j];
    const Vec2 yj = y[j];
    const auto [value_start, row_start, below] = columns[j];
    const double* value = values + value_start;
    const int* row = rows + row_start;
    for (int p = 0; p < below; ++p) {
      Vec2& yi = y[row[p]];
      yi[0] -= value[p] * yj[0];
      yi[1] -= value[p] * yj[1];
    }
  }
  if constexpr (!is_ll) {
    for (std::size_t j = 0; j < n; ++j) y[j][0] /= diagonal[j], y[j][1] /= diagonal[j];
  }
  for (std::size_t j = n; j-- > 0;) {
    Vec2 yj = y[j];
    const auto [value_start, row_start, below] = columns[j];
    const double* value = values + value_start;
    const int* row = rows + row_start;
    for (int p = 0; p < below; ++p) {
      const Vec2& yi = y[row[p]];
      yj[0] -= value[p] * yi[0];
      yj[1] -= value[p] * yi[1];
    }
    if constexpr (is_ll) yj[0] /= diagonal[j], yj[1] /= diagonal[j];
    y[j] = yj;
  }
}

// The lower triangle of the matrix by columns, each column's rows in order and repeated entries
// summed: all that either factorisation reads, assembled in two passes over the entries (through
// Eigen's triplets, the whole matrix was copied three times, a twentieth of a large job).
Eigen::SparseMatrix<double> lower_triangle(std::size_t n, std::span<const PlanarSolver::Entry> entries) {
  std::vector<int> start(n + 1, 0);
  for (const auto& e : entries) {
    if (e.row >= e.col) ++start[e.col + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::pair<int, double>> by_column(static_cast<std::size_t>(start[n]));  // row, value
  std::vector<int> next(start.begin(), start.end() - 1);
  for (const auto& e : entries) {
    if (e.row >= e.col) by_column[static_cast<std::size_t>(next[e.col]++)] = {static_cast<int>(e.row), e.value};
  }
  Eigen::SparseMatrix<double> matrix(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  matrix.resizeNonZeros(static_cast<Eigen::Index>(by_column.size()));  // an upper bound until the sums
  int* outer = matrix.outerIndexPtr();
  int* inner = matrix.innerIndexPtr();
  double* value = matrix.valuePtr();
  int kept = 0;
  for (std::size_t j = 0; j < n; ++j) {
    outer[j] = kept;
    const auto first = by_column.begin() + start[j], last = by_column.begin() + start[j + 1];
    std::sort(first, last, [](const auto& a, const auto& b) { return a.first < b.first; });
    for (auto it = first; it != last; ++it) {
      if (kept > outer[j] && inner[kept - 1] == it->first) {
        value[kept - 1] += it->second;
      } else {
        inner[kept] = it->first;
        value[kept++] = it->second;
      }
    }
  }
  outer[n] = kept;
  matrix.resizeNonZeros(kept);
  return matrix;
}

}  // namespace

PlanarSolver::PlanarSolver(std::size_t n, std::span<const Entry> entries) {
  if (n == 0) {
    factor_ = std::make_shared<Factor>();
    return;
  }
  Eigen::SparseMatrix<double> matrix = lower_triangle(n, entries);
  factor_ = n < cholmod_from ? factorise_by_eigen(matrix) : factorise_by_cholmod(matrix);
  permuted_.resize(factor_ ? n : 0);
}

void PlanarSolver::solve_in_place(std::span<Vec2> x) {
  const std::size_t n = permuted_.size();
  const int* pivot = factor_->pivot.data();
  Vec2* y = permuted_.data();
  for (std::size_t k = 0; k < n; ++k) y[k] = x[static_cast<std::size_t>(pivot[k])];
  if (factor_->is_ll) {
    solve_permuted<true>(*factor_, y);
  } else {
    solve_permuted<false>(*factor_, y);
  }
  for (std::size_t k = 0; k < n; ++k) x[static_cast<std::size_t>(pivot[k])] = y[k];
}

}  // namespace flatcut
