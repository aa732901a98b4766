#include "core/numerics/anderson_acceleration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace flatcut {
namespace {

// A slow linear contraction, the shape of a local-global iteration near its fixed point: each
// coordinate's error shrinks by its own factor, the slowest by 0.99 per step.
struct SlowContraction {
  std::vector<double> rate, fixed_point;
  explicit SlowContraction(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      rate.push_back(0.5 + 0.49 * static_cast<double>(i) / static_cast<double>(n - 1));
      fixed_point.push_back(std::sin(static_cast<double>(i)));
    }
  }
  std::vector<double> apply(const std::vector<double>& x) const {
    std::vector<double> g(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) g[i] = fixed_point[i] + rate[i] * (x[i] - fixed_point[i]);
    return g;
  }
  double error(const std::vector<double>& x) const {
    double worst = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) worst = std::max(worst, std::abs(x[i] - fixed_point[i]));
    return worst;
  }
};

// The errors left after `steps` steps from zero, plain and accelerated over `history` steps.
struct Errors {
  double plain, accelerated;
};

Errors after_steps(const SlowContraction& map, std::size_t history, int steps) {
  const std::size_t n = map.rate.size();
  std::vector<double> plain(n, 0.0), accelerated(n, 0.0);
  AndersonAcceleration anderson(n, history);
  for (int step = 0; step < steps; ++step) {
    plain = map.apply(plain);
    const std::vector<double> g = map.apply(accelerated);
    std::vector<double> next = g;
    anderson.accelerate(accelerated, g, next);
    accelerated = next;
  }
  return {map.error(plain), map.error(accelerated)};
}

TEST(AndersonAcceleration, FirstStepHasNothingToCombine) {
  AndersonAcceleration anderson(3, 5);
  const std::vector<double> x{0, 0, 0}, g{1, 2, 3};
  std::vector<double> accelerated{7, 7, 7};
  EXPECT_FALSE(anderson.accelerate(x, g, accelerated));
  EXPECT_EQ(accelerated, (std::vector<double>{7, 7, 7}));
  EXPECT_TRUE(anderson.accelerate(g, g, accelerated));
}

TEST(AndersonAcceleration, ReachesTheFixedPointOfASlowContractionFarSooner) {
  const SlowContraction map(4);
  const Errors errors = after_steps(map, 5, 12);
  // Four modes and five steps of history: the combination solves the linear map exactly, to rounding;
  // the plain iteration still carries 0.99^12 of its slowest mode's error.
  EXPECT_LT(errors.accelerated, 1e-9);
  EXPECT_GT(errors.plain, 0.5 * std::pow(0.99, 12) * std::abs(map.fixed_point[3]));
}

TEST(AndersonAcceleration, KeepsOnlyTheLatestStepsOnceTheHistoryIsFull) {
  // With a history of 2 the combination spans two modes of six: it helps, but cannot be exact.
  const Errors errors = after_steps(SlowContraction(6), 2, 40);
  EXPECT_LT(errors.accelerated, 0.1 * errors.plain);
  EXPECT_GT(errors.accelerated, 1e-12);
}

}  // namespace
}  // namespace flatcut
