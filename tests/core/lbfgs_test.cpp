// The L-BFGS history and its two-loop recursion, on quadratics whose answers are known.
#include "core/numerics/lbfgs.h"

#include <gtest/gtest.h>

#include <array>

namespace flatcut {
namespace {

// f(x) = 1/2 x^T A x - b^T x with A = [[4, 1], [1, 3]], b = (1, 2): the minimum is A^-1 b = (1/11, 7/11).
constexpr std::array<std::array<double, 2>, 2> A{{{4, 1}, {1, 3}}};
std::vector<double> gradient_at(const std::vector<double>& x) {
  return {A[0][0] * x[0] + A[0][1] * x[1] - 1, A[1][0] * x[0] + A[1][1] * x[1] - 2};
}

TEST(Lbfgs, WithoutHistoryTheDirectionIsTheInitialInverseHessians) {
  LbfgsHistory history(2, 5);
  std::vector<double> q{1.0, -2.0};
  history.apply_inverse_hessian(q, [](std::span<double> v) {
    for (double& d : v) d *= 0.5;
  });
  EXPECT_EQ(q, (std::vector<double>{0.5, -1.0}));
  EXPECT_TRUE(history.empty());
}

TEST(Lbfgs, TwoConjugatePairsOfAQuadraticGiveItsNewtonStep) {
  // Two A-conjugate steps of a 2D quadratic (s1^T A s2 = 0): the BFGS updates keep the secant equation
  // H y = s of both pairs, so H = A^-1 whatever H0 is, and the step -H g lands on the minimum.
  LbfgsHistory history(2, 5);
  std::vector<double> x0{0, 0}, x1{1, 0}, x2{2, -4};  // s1 = (1, 0), s2 = (1, -4): (4, 1) . (1, -4) = 0
  history.push(x0, x1, gradient_at(x0), gradient_at(x1));
  history.push(x1, x2, gradient_at(x1), gradient_at(x2));
  std::vector<double> direction = gradient_at(x2);
  history.apply_inverse_hessian(direction, [&](std::span<double> q) {
    const double scale = history.newest_scale();
    for (double& d : q) d *= scale;
  });
  EXPECT_NEAR(x2[0] - direction[0], 1.0 / 11, 1e-12);
  EXPECT_NEAR(x2[1] - direction[1], 7.0 / 11, 1e-12);
}

TEST(Lbfgs, APairAlongWhichTheFunctionDoesNotCurveUpIsNotKept) {
  LbfgsHistory history(2, 3);
  // The gradient falls along the step: s . y < 0.
  history.push(std::vector<double>{0, 0}, std::vector<double>{1, 0}, std::vector<double>{1, 0}, std::vector<double>{0, 0});
  EXPECT_TRUE(history.empty());
  // With a ratio, a pair nearly orthogonal to its gradient change is refused too.
  LbfgsHistory strict(2, 3, 0.5);
  strict.push(std::vector<double>{0, 0}, std::vector<double>{1, 0}, std::vector<double>{0, 0}, std::vector<double>{0.1, 1});
  EXPECT_TRUE(strict.empty());
  strict.push(std::vector<double>{0, 0}, std::vector<double>{1, 0}, std::vector<double>{0, 0}, std::vector<double>{1, 0.1});
  EXPECT_FALSE(strict.empty());
}

TEST(Lbfgs, TheOldestPairGoesWhenTheMemoryIsFull) {
  // Memory 1: only the newest pair counts, so the scale is that pair's s.y / y.y.
  LbfgsHistory history(1, 1);
  history.push(std::vector<double>{0}, std::vector<double>{1}, std::vector<double>{0}, std::vector<double>{2});
  EXPECT_DOUBLE_EQ(history.newest_scale(), 0.5);
  history.push(std::vector<double>{1}, std::vector<double>{2}, std::vector<double>{2}, std::vector<double>{6});
  EXPECT_DOUBLE_EQ(history.newest_scale(), 0.25);
  std::vector<double> q{4.0};
  history.apply_inverse_hessian(q, [](std::span<double>) {});
  // One pair (s = 1, y = 4) of a 1D quadratic: H = s / y = 1/4 whatever H0 is.
  EXPECT_DOUBLE_EQ(q[0], 1.0);
}

}  // namespace
}  // namespace flatcut
