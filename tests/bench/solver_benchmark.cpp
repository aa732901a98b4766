// The planar solver alone: ordering, factorising and solving the spring system of a triangulated n x n
// grid (edge springs and the hinge springs across every interior edge, as the flattening builds it),
// so that a change to the ordering, the factorisation or the solve loop is measured without the rest
// of a job.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/numerics/nested_dissection.h"
#include "core/numerics/planar_solver.h"
#include "core/platform/heap_policy.h"

namespace {

using flatcut::PlanarSolver;

// Unknown 0 pinned, as in the flattening: the other n^2 - 1 vertices are the unknowns.
std::vector<PlanarSolver::Entry> grid_springs(std::uint32_t n) {
  std::vector<PlanarSolver::Entry> entries;
  const auto spring = [&](std::uint32_t a, std::uint32_t b) {
    if (a > 0) entries.push_back({a - 1, a - 1, 1.0});
    if (b > 0) entries.push_back({b - 1, b - 1, 1.0});
    if (a > 0 && b > 0) entries.push_back({a - 1, b - 1, -1.0}), entries.push_back({b - 1, a - 1, -1.0});
  };
  const auto id = [n](std::uint32_t i, std::uint32_t j) { return i * n + j; };
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t j = 0; j < n; ++j) {
      // Each square split along its diagonal (i, j) - (i + 1, j + 1).
      if (j + 1 < n) spring(id(i, j), id(i, j + 1));
      if (i + 1 < n) spring(id(i, j), id(i + 1, j));
      if (i + 1 < n && j + 1 < n) spring(id(i, j), id(i + 1, j + 1));
      // Hinges: across the diagonal, across the square's right edge and across its bottom edge.
      if (i + 1 < n && j + 1 < n) spring(id(i, j + 1), id(i + 1, j));
      if (i + 1 < n && j + 2 < n) spring(id(i, j + 1), id(i + 1, j + 2));
      if (i + 2 < n && j + 1 < n) spring(id(i + 1, j), id(i + 2, j + 1));
    }
  }
  return entries;
}

// The nested dissection that orders CHOLMOD's factorisations, on the same grid's lower triangle.
void BM_NestedDissection(benchmark::State& state) {
  const auto n = static_cast<std::uint32_t>(state.range(0));
  const std::size_t unknowns = std::size_t{n} * n - 1;
  std::vector<std::pair<int, int>> lower;  // column, row
  for (const auto& e : grid_springs(n)) {
    if (e.row > e.col) lower.emplace_back(static_cast<int>(e.col), static_cast<int>(e.row));
  }
  std::sort(lower.begin(), lower.end());
  lower.erase(std::unique(lower.begin(), lower.end()), lower.end());
  std::vector<int> column_start(unknowns + 1, 0), rows;
  for (const auto& [col, row] : lower) ++column_start[static_cast<std::size_t>(col) + 1], rows.push_back(row);
  for (std::size_t j = 0; j < unknowns; ++j) column_start[j + 1] += column_start[j];
  for (auto _ : state) {
    const std::vector<int> parts = flatcut::nested_dissection_parts({column_start, rows});
    benchmark::DoNotOptimize(parts.data());
  }
  state.counters["unknowns"] = static_cast<double>(unknowns);
}

void BM_Factorise(benchmark::State& state) {
  const auto n = static_cast<std::uint32_t>(state.range(0));
  const auto entries = grid_springs(n);
  for (auto _ : state) {
    PlanarSolver solver(std::size_t{n} * n - 1, entries);
    benchmark::DoNotOptimize(solver.ok());
  }
  state.counters["unknowns"] = static_cast<double>(n) * n - 1;
}

void BM_Solve(benchmark::State& state) {
  const auto n = static_cast<std::uint32_t>(state.range(0));
  const auto storage = state.range(1) != 0 ? PlanarSolver::Storage::rounded : PlanarSolver::Storage::exact;
  PlanarSolver solver(std::size_t{n} * n - 1, grid_springs(n), storage);
  std::vector<flatcut::Vec2> x(solver.size(), {1.0, -1.0});
  for (auto _ : state) {
    solver.solve_in_place(x);
    benchmark::DoNotOptimize(x.data());
  }
  state.counters["unknowns"] = static_cast<double>(solver.size());
}

}  // namespace

// 120^2 (Eigen's factorisation), 480^2 and 680^2 (CHOLMOD's; the last about the 921.6k hemisphere's
// 462k unknowns); BM_Solve's second argument: the factor exact (0) or rounded to float (1).
BENCHMARK(BM_NestedDissection)->Arg(480)->Arg(680)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Factorise)->Arg(120)->Arg(480)->Arg(680)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Solve)->ArgsProduct({{120, 480, 680}, {0, 1}})->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  flatcut::keep_freed_memory_for_reuse();  // as the tool and the service do
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
}
