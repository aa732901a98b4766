#include "core/numerics/planar_solver.h"

#include <Eigen/CholmodSupport>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <numeric>
#include <utility>

#include "core/platform/huge_pages.h"
#include "core/numerics/nested_dissection.h"

namespace flatcut {
namespace {

// From this many unknowns on, CHOLMOD factorises (supernodal where the factor is dense enough to pay
// for it, by CHOLMOD's own flops-per-entry rule), below it Eigen's simplicial factorisation, whose
// set-up costs less on the sparse factors of small pieces (docs/decisions.md, "cholmod_from").
constexpr std::size_t cholmod_from = 30000;

// The same for Unknowns::point_coordinates, whose two coordinates couple only at some points: there
// Eigen's minimum-degree order and factor beat CHOLMOD's on nested-dissection parts at every size
// measured (docs/decisions.md, "the conformal map's factor"), up to 200,000 unknowns; above that
// CHOLMOD, as for the other systems, until measured.
constexpr std::size_t cholmod_for_coordinates_from = 400000;

// CHOLMOD's allocations, its supernodal factor's the largest, with advise_huge_pages() on each
// (malloc_in_huge_pages for its mallocs).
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
    SuiteSparse_config.malloc_func = malloc_in_huge_pages;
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

// The factor where the library left it, read by the solve's own loops. CHOLMOD's own supernodal solve
// calls BLAS once per supernode, which made the flip-cut rounds' many solves slower than their
// factorisations; copying the factor into one layout touched all of it again (on large meshes, a tenth
// of the job in page faults). Storage::rounded copies it once all the same, halving what every solve reads.
struct PlanarSolver::Factor {
  // Simplicial L D L^T, L unit: column k (the k-th pivot) has `below` entries under its diagonal, values
  // from values[value_start] in rows from rows[row_start]; D in `diagonal`.
  struct Column {
    int value_start, row_start, below;
  };
  std::vector<Column> columns;
  std::vector<double> diagonal;
  // Supernodal L L^T, if not empty: a supernode's `width` consecutive columns from first_column are one
  // dense block by columns, `height` rows (its own columns' rows first, then the rows below them)
  // stored once from rows[row_start], values from values[value_start].
  struct Supernode {
    int first_column, width, height, value_start, row_start;
  };
  std::vector<Supernode> supernodes;
  int most_rows_below = 0;     // of any supernode: the solve's scratch
  std::vector<int> pivot;      // the unknown that the k-th pivot eliminates
  const int* rows = nullptr;
  const double* values = nullptr;
  // Whichever library holds the storage; neither once rounded.
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>>> eigen;
  std::unique_ptr<Cholmod> cholmod;
  // Storage::rounded: the values in float and the rows copied (`values` is then null).
  bool is_rounded = false;
  HugePageVector<float> rounded_values;
  HugePageVector<int> own_rows;
  std::size_t value_count = 0, row_count = 0;  // of the library's arrays, as read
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
  factor->value_count = factor->row_count = static_cast<std::size_t>(start[n]);
  const Eigen::VectorXd d = ldlt.vectorD();  // a copy, not a view: taken once
  factor->diagonal.assign(d.begin(), d.end());
  factor->pivot.resize(n);
  const auto& order = ldlt.permutationP().indices();
  for (std::size_t i = 0; i < n; ++i) factor->pivot[static_cast<std::size_t>(order[static_cast<Eigen::Index>(i)])] = static_cast<int>(i);
  return factor;
}

// CHOLMOD's supernode s: columns super[s] .. super[s + 1] - 1, rows from s[pi[s]], values from x[px[s]].
void read_supernodes(const cholmod_factor& supernodal, PlanarSolver::Factor& factor) {
  const int* super = static_cast<const int*>(supernodal.super);
  const int* pi = static_cast<const int*>(supernodal.pi);
  const int* px = static_cast<const int*>(supernodal.px);
  factor.rows = static_cast<const int*>(supernodal.s);
  factor.values = static_cast<const double*>(supernodal.x);
  factor.supernodes.resize(supernodal.nsuper);
  for (std::size_t s = 0; s < supernodal.nsuper; ++s) {
    const PlanarSolver::Factor::Supernode node{super[s], super[s + 1] - super[s], pi[s + 1] - pi[s], px[s], pi[s]};
    factor.supernodes[s] = node;
    factor.most_rows_below = std::max(factor.most_rows_below, node.height - node.width);
  }
  factor.value_count = static_cast<std::size_t>(px[supernodal.nsuper]);
  factor.row_count = static_cast<std::size_t>(pi[supernodal.nsuper]);
}

// A packed simplicial L D L^T: column j from p[j], its pivot first.
void read_simplicial(const cholmod_factor& simplicial, PlanarSolver::Factor& factor) {
  factor.columns.resize(simplicial.n);
  factor.diagonal.resize(simplicial.n);
  const int* start = static_cast<const int*>(simplicial.p);
  factor.rows = static_cast<const int*>(simplicial.i);
  factor.values = static_cast<const double*>(simplicial.x);
  for (std::size_t j = 0; j < simplicial.n; ++j) {
    factor.diagonal[j] = factor.values[start[j]];
    factor.columns[j] = {start[j] + 1, start[j] + 1, start[j + 1] - start[j] - 1};
  }
  factor.value_count = factor.row_count = static_cast<std::size_t>(start[simplicial.n]);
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
  // CHOLMOD's own choice, which tries METIS on the larger systems, spent more time ordering them
  // than factorising them (nested_dissection.h); the parts constrain CAMD, as CHOLMOD's own nested
  // dissection has METIS's parts do.
  const SymmetricPattern pattern{{matrix.outerIndexPtr(), n + 1}, {matrix.innerIndexPtr(), static_cast<std::size_t>(matrix.nonZeros())}};
  std::vector<int> parts = nested_dissection_parts(pattern);
  std::vector<int> order(n);
  if (!cholmod_camd(&lower, nullptr, 0, parts.data(), order.data(), &cholmod.common)) return nullptr;
  cholmod.common.nmethods = 1;
  cholmod.common.method[0].ordering = CHOLMOD_GIVEN;
  cholmod.factor = cholmod_analyze_p(&lower, order.data(), nullptr, 0, &cholmod.common);
  if (cholmod.factor == nullptr || !cholmod_factorize(&lower, cholmod.factor, &cholmod.common) ||
      cholmod.common.status != CHOLMOD_OK || cholmod.factor->minor != n) {
    return nullptr;
  }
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

// Storage::rounded: the values to float and the rows into the factor's own arrays, the library's
// storage released (the diagonal of L D L^T, one value per unknown, stays as it is).
void round_to_float(PlanarSolver::Factor& factor) {
  factor.rounded_values.assign(factor.values, factor.values + factor.value_count);
  factor.own_rows.assign(factor.rows, factor.rows + factor.row_count);
  factor.rows = factor.own_rows.data();
  factor.values = nullptr;
  factor.eigen.reset();
  factor.cholmod.reset();
  factor.is_rounded = true;
}

// A Vec2's two coordinates in one register (GCC's and Clang's vector extension), so that the solves
// below update both with one instruction: on std::array the transposed blocks' sums stayed scalar.
// Each lane computes what the scalar code did, in the same order: the same results to the bit.
using Pair = double __attribute__((vector_size(16)));
inline Pair load(const Vec2& v) {
  Pair p;
  std::memcpy(&p, v.data(), sizeof p);
  return p;
}
inline void store(Vec2& v, Pair p) { std::memcpy(v.data(), &p, sizeof p); }
template <typename Value>
inline Pair both(Value x) {
  const auto d = static_cast<double>(x);
  return Pair{d, d};
}

// The three triangular passes of L D L^T on y (the right-hand side in pivot order): L y' = y, y'' =
// D^-1 y', L^T y = y''.
template <typename Value>
void solve_by_columns(const PlanarSolver::Factor& factor, const Value* values, Vec2* y) {
  const std::size_t n = factor.columns.size();
  const PlanarSolver::Factor::Column* columns = factor.columns.data();
  const int* rows = factor.rows;
  for (std::size_t j = 0; j < n; ++j) {
    const Pair yj = load(y[j]);
    const auto [value_start, row_start, below] = columns[j];
    const Value* value = values + value_start;
    const int* row = rows + row_start;
    for (int p = 0; p < below; ++p) store(y[row[p]], load(y[row[p]]) - both(value[p]) * yj);
  }
  for (std::size_t j = 0; j < n; ++j) store(y[j], load(y[j]) / both(factor.diagonal[j]));
  for (std::size_t j = n; j-- > 0;) {
    Pair yj = load(y[j]);
    const auto [value_start, row_start, below] = columns[j];
    const Value* value = values + value_start;
    const int* row = rows + row_start;
    for (int p = 0; p < below; ++p) yj -= both(value[p]) * load(y[row[p]]);
    store(y[j], yj);
  }
}

// below += B own for a supernode's block B below its diagonal block (`rows` rows, `width` columns by
// columns, `stride` apart) and its own columns' values: four columns per pass over the rows, so that
// `below` is read and written once per four entries.
template <typename Value>
void add_block_times(const Value* block, int stride, int rows, int width, const Vec2* own, Vec2* below) {
  int j = 0;
  for (; j + 4 <= width; j += 4) {
    const Value* c = block + static_cast<std::ptrdiff_t>(j) * stride;
    const Value* c1 = c + stride;
    const Value* c2 = c1 + stride;
    const Value* c3 = c2 + stride;
    const Pair y0 = load(own[j]), y1 = load(own[j + 1]), y2 = load(own[j + 2]), y3 = load(own[j + 3]);
    for (int r = 0; r < rows; ++r) {
      store(below[r], load(below[r]) + (both(c[r]) * y0 + both(c1[r]) * y1 + both(c2[r]) * y2 + both(c3[r]) * y3));
    }
  }
  for (; j < width; ++j) {
    const Value* c = block + static_cast<std::ptrdiff_t>(j) * stride;
    const Pair yj = load(own[j]);
    for (int r = 0; r < rows; ++r) store(below[r], load(below[r]) + both(c[r]) * yj);
  }
}

// own -= B^T below, the transpose of add_block_times(): four columns' sums per pass over the rows.
template <typename Value>
void subtract_block_transpose_times(const Value* block, int stride, int rows, int width, const Vec2* below, Vec2* own) {
  int j = 0;
  for (; j + 4 <= width; j += 4) {
    const Value* c = block + static_cast<std::ptrdiff_t>(j) * stride;
    const Value* c1 = c + stride;
    const Value* c2 = c1 + stride;
    const Value* c3 = c2 + stride;
    Pair s0{0, 0}, s1{0, 0}, s2{0, 0}, s3{0, 0};
    for (int r = 0; r < rows; ++r) {
      const Pair b = load(below[r]);
      s0 += both(c[r]) * b;
      s1 += both(c1[r]) * b;
      s2 += both(c2[r]) * b;
      s3 += both(c3[r]) * b;
    }
    store(own[j], load(own[j]) - s0);
    store(own[j + 1], load(own[j + 1]) - s1);
    store(own[j + 2], load(own[j + 2]) - s2);
    store(own[j + 3], load(own[j + 3]) - s3);
  }
  for (; j < width; ++j) {
    const Value* c = block + static_cast<std::ptrdiff_t>(j) * stride;
    Pair sum{0, 0};
    for (int r = 0; r < rows; ++r) sum += both(c[r]) * load(below[r]);
    store(own[j], load(own[j]) - sum);
  }
}

// L y' = y, then L^T y = y', a supernode at a time: its diagonal block is solved densely in place
// (its columns are consecutive pivots), and the rows below it go through `below`, gathered or
// scattered once per supernode (their indices read once, not once per column), so that the inner
// loops run over contiguous memory. The loop by columns read a row index and scattered into y per
// entry.
template <typename Value>
void solve_supernodal(const PlanarSolver::Factor& factor, const Value* values, Vec2* y, Vec2* below) {
  for (const auto& node : factor.supernodes) {
    Vec2* own = y + node.first_column;
    const Value* block = values + node.value_start;
    for (int j = 0; j < node.width; ++j) {
      const Value* column = block + static_cast<std::ptrdiff_t>(j) * node.height;
      const Pair yj = load(own[j]) / both(column[j]);
      store(own[j], yj);
      for (int r = j + 1; r < node.width; ++r) store(own[r], load(own[r]) - both(column[r]) * yj);
    }
    const int rows_below = node.height - node.width;
    std::fill(below, below + rows_below, Vec2{0.0, 0.0});
    add_block_times(block + node.width, node.height, rows_below, node.width, own, below);
    const int* row = factor.rows + node.row_start + node.width;
    for (int r = 0; r < rows_below; ++r) store(y[row[r]], load(y[row[r]]) - load(below[r]));
  }
  for (auto node = factor.supernodes.rbegin(); node != factor.supernodes.rend(); ++node) {
    Vec2* own = y + node->first_column;
    const Value* block = values + node->value_start;
    const int rows_below = node->height - node->width;
    const int* row = factor.rows + node->row_start + node->width;
    for (int r = 0; r < rows_below; ++r) below[r] = y[row[r]];
    subtract_block_transpose_times(block + node->width, node->height, rows_below, node->width, below, own);
    for (int j = node->width; j-- > 0;) {
      const Value* column = block + static_cast<std::ptrdiff_t>(j) * node->height;
      Pair yj = load(own[j]);
      for (int r = j + 1; r < node->width; ++r) yj -= both(column[r]) * load(own[r]);
      store(own[j], yj / both(column[j]));
    }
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
  HugePageVector<std::pair<int, double>> by_column(static_cast<std::size_t>(start[n]));  // row, value
  std::vector<int> next(start.begin(), start.end() - 1);
  for (const auto& e : entries) {
    if (e.row >= e.col) by_column[static_cast<std::size_t>(next[e.col]++)] = {static_cast<int>(e.row), e.value};
  }
  Eigen::SparseMatrix<double> matrix(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  matrix.resizeNonZeros(static_cast<Eigen::Index>(by_column.size()));  // an upper bound until the sums
  advise_huge_pages(matrix.valuePtr(), by_column.size() * sizeof(double));
  advise_huge_pages(matrix.innerIndexPtr(), by_column.size() * sizeof(int));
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

// The solve in the factor's own order, with its values as stored.
template <typename Value>
void solve_permuted(const PlanarSolver::Factor& factor, const Value* values, Vec2* y, std::vector<Vec2>& below) {
  if (factor.supernodes.empty()) {
    solve_by_columns(factor, values, y);
  } else {
    below.resize(static_cast<std::size_t>(factor.most_rows_below));
    solve_supernodal(factor, values, y, below.data());
  }
}

}  // namespace

PlanarSolver::PlanarSolver(std::size_t n, std::span<const Entry> entries, Storage storage, Unknowns unknowns) {
  if (n == 0) {
    factor_ = std::make_shared<Factor>();
    return;
  }
  Eigen::SparseMatrix<double> matrix = lower_triangle(n, entries);
  const std::size_t by_cholmod_from = unknowns == Unknowns::point_coordinates ? cholmod_for_coordinates_from : cholmod_from;
  std::shared_ptr<Factor> factor = n < by_cholmod_from ? factorise_by_eigen(matrix) : factorise_by_cholmod(matrix);
  if (factor && storage == Storage::rounded) round_to_float(*factor);
  factor_ = std::move(factor);
  permuted_.resize(factor_ ? n : 0);
}

void PlanarSolver::solve_in_place(std::span<Vec2> x) {
  const std::size_t n = permuted_.size();
  const int* pivot = factor_->pivot.data();
  Vec2* y = permuted_.data();
  for (std::size_t k = 0; k < n; ++k) y[k] = x[static_cast<std::size_t>(pivot[k])];
  if (factor_->is_rounded) {
    solve_permuted(*factor_, factor_->rounded_values.data(), y, below_);
  } else {
    solve_permuted(*factor_, factor_->values, y, below_);
  }
  for (std::size_t k = 0; k < n; ++k) x[static_cast<std::size_t>(pivot[k])] = y[k];
}

}  // namespace flatcut
