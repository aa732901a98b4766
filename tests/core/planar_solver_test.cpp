#include "core/numerics/planar_solver.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace flatcut {
namespace {

// The graph Laplacian of an n x n grid with diagonals, plus `shift` on the diagonal: symmetric
// positive definite for shift > 0, the kind of matrix the flattening's global steps factorise.
std::vector<PlanarSolver::Entry> grid_laplacian(std::uint32_t n, double shift) {
  std::vector<PlanarSolver::Entry> entries;
  const auto id = [n](std::uint32_t i, std::uint32_t j) { return i * n + j; };
  const auto spring = [&](std::uint32_t a, std::uint32_t b, double weight) {
    entries.push_back({a, a, weight});
    entries.push_back({b, b, weight});
    entries.push_back({a, b, -weight});
    entries.push_back({b, a, -weight});
  };
  for (std::uint32_t i = 0; i < n; ++i) {
    for (std::uint32_t j = 0; j < n; ++j) {
      entries.push_back({id(i, j), id(i, j), shift});
      if (j + 1 < n) spring(id(i, j), id(i, j + 1), 1.0 + 0.1 * i);
      if (i + 1 < n) spring(id(i, j), id(i + 1, j), 2.0);
      if (i + 1 < n && j + 1 < n) spring(id(i, j), id(i + 1, j + 1), 0.5 + 0.01 * j);
    }
  }
  return entries;
}

// A x, from the entries themselves.
std::vector<Vec2> times(const std::vector<PlanarSolver::Entry>& entries, const std::vector<Vec2>& x) {
  std::vector<Vec2> product(x.size(), {0.0, 0.0});
  for (const auto& e : entries) {
    product[e.row][0] += e.value * x[e.col][0];
    product[e.row][1] += e.value * x[e.col][1];
  }
  return product;
}

// The largest residual |A x - b| of the solver's solution x for a varied right-hand side b.
double worst_residual(PlanarSolver& solver, const std::vector<PlanarSolver::Entry>& entries) {
  std::vector<Vec2> rhs(solver.size());
  for (std::size_t i = 0; i < rhs.size(); ++i) rhs[i] = {std::cos(0.01 * static_cast<double>(i)), static_cast<double>(i % 5) - 2.0};
  std::vector<Vec2> x = rhs;
  solver.solve_in_place(x);
  const std::vector<Vec2> product = times(entries, x);
  double worst = 0.0;
  for (std::size_t i = 0; i < rhs.size(); ++i) {
    worst = std::max({worst, std::abs(product[i][0] - rhs[i][0]), std::abs(product[i][1] - rhs[i][1])});
  }
  return worst;
}

TEST(PlanarSolver, SolvesBothCoordinatesOfAGridLaplacian) {
  const std::uint32_t n = 30;
  const auto entries = grid_laplacian(n, 1e-3);
  PlanarSolver solver(n * n, entries);
  ASSERT_TRUE(solver.ok());
  EXPECT_EQ(solver.size(), n * n);
  std::vector<Vec2> rhs(n * n);
  for (std::size_t i = 0; i < rhs.size(); ++i) rhs[i] = {std::sin(0.1 * static_cast<double>(i)), static_cast<double>(i % 7) - 3.0};
  std::vector<Vec2> x = rhs;
  solver.solve_in_place(x);
  const std::vector<Vec2> product = times(entries, x);
  for (std::size_t i = 0; i < rhs.size(); ++i) {
    EXPECT_NEAR(product[i][0], rhs[i][0], 1e-8) << "row " << i;
    EXPECT_NEAR(product[i][1], rhs[i][1], 1e-8) << "row " << i;
  }
  // The factor is reused: a second right-hand side is solved as well.
  std::vector<Vec2> again(rhs.size(), {1.0, -1.0});
  const std::vector<Vec2> ones = again;
  solver.solve_in_place(again);
  const std::vector<Vec2> second = times(entries, again);
  for (std::size_t i = 0; i < rhs.size(); ++i) EXPECT_NEAR(second[i][0], ones[i][0], 1e-8) << "row " << i;
}

TEST(PlanarSolver, SolvesALargeSystemFactorisedByCholmod) {
  // 40,000 unknowns of a grid: past the size from which CHOLMOD factorises, in supernodes.
  const std::uint32_t n = 200;
  const auto entries = grid_laplacian(n, 1e-3);
  PlanarSolver solver(n * n, entries);
  ASSERT_TRUE(solver.ok());
  EXPECT_LT(worst_residual(solver, entries), 1e-8);
}

TEST(PlanarSolver, SolvesALargeChainFactorisedByCholmodSimplicially) {
  // 40,000 unknowns in a chain: too sparse a factor for CHOLMOD's supernodes, so its simplicial branch.
  const std::uint32_t n = 40000;
  std::vector<PlanarSolver::Entry> entries;
  for (std::uint32_t i = 0; i < n; ++i) {
    entries.push_back({i, i, 1e-3});
    if (i + 1 == n) continue;
    const double weight = 1.0 + 0.5 * std::sin(0.001 * i);
    entries.push_back({i, i, weight});
    entries.push_back({i + 1, i + 1, weight});
    entries.push_back({i, i + 1, -weight});
    entries.push_back({i + 1, i, -weight});
  }
  PlanarSolver solver(n, entries);
  ASSERT_TRUE(solver.ok());
  EXPECT_LT(worst_residual(solver, entries), 1e-8);
}

// The largest difference between two solutions, relative to the largest coordinate of the second.
double relative_difference(const std::vector<Vec2>& x, const std::vector<Vec2>& reference) {
  double worst = 0.0, scale = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    worst = std::max({worst, std::abs(x[i][0] - reference[i][0]), std::abs(x[i][1] - reference[i][1])});
    scale = std::max({scale, std::abs(reference[i][0]), std::abs(reference[i][1])});
  }
  return worst / scale;
}

// A factor rounded to float: one solve comes near the exact solution without being it, and
// corrections x += solve(b - A x) reach it.
void expect_rounded_corrections_converge(std::uint32_t n) {
  const auto entries = grid_laplacian(n, 1e-3);
  PlanarSolver exact(n * n, entries);
  PlanarSolver rounded(n * n, entries, PlanarSolver::Storage::rounded);
  ASSERT_TRUE(rounded.ok());
  std::vector<Vec2> rhs(n * n);
  for (std::size_t i = 0; i < rhs.size(); ++i) rhs[i] = {std::cos(0.01 * static_cast<double>(i)), static_cast<double>(i % 5) - 2.0};
  std::vector<Vec2> solution = rhs;
  exact.solve_in_place(solution);
  std::vector<Vec2> x = rhs;
  rounded.solve_in_place(x);
  const double first = relative_difference(x, solution);
  EXPECT_GT(first, 1e-10) << "the factor was not rounded";
  EXPECT_LT(first, 1e-4);
  for (int correction = 0; correction < 4; ++correction) {
    const std::vector<Vec2> product = times(entries, x);
    std::vector<Vec2> residual(rhs.size());
    for (std::size_t i = 0; i < rhs.size(); ++i) residual[i] = {rhs[i][0] - product[i][0], rhs[i][1] - product[i][1]};
    rounded.solve_in_place(residual);
    for (std::size_t i = 0; i < rhs.size(); ++i) x[i] = {x[i][0] + residual[i][0], x[i][1] + residual[i][1]};
  }
  EXPECT_LT(relative_difference(x, solution), 1e-10);
}

TEST(PlanarSolver, RoundedFactorsCorrectionsReachTheExactSolution) {
  expect_rounded_corrections_converge(30);   // Eigen's simplicial factor
  expect_rounded_corrections_converge(200);  // CHOLMOD's supernodal one
}

TEST(PlanarSolver, ReportsALargeMatrixItCannotFactorise) {
  // Indefinite (a negative shift): CHOLMOD's Cholesky refuses it.
  const std::uint32_t n = 200;
  EXPECT_FALSE(PlanarSolver(n * n, grid_laplacian(n, -1e-3)).ok());
}

TEST(PlanarSolver, ReportsAMatrixItCannotFactorise) {
  // Row and column 1 are empty: the matrix is singular.
  const std::vector<PlanarSolver::Entry> entries = {{0, 0, 2.0}, {2, 2, 1.0}};
  EXPECT_FALSE(PlanarSolver(3, entries).ok());
}

TEST(PlanarSolver, AnEmptySystemIsSolved) {
  PlanarSolver solver(0, {});
  EXPECT_TRUE(solver.ok());
  std::vector<Vec2> nothing;
  solver.solve_in_place(nothing);
}

}  // namespace
}  // namespace flatcut
