#include "core/numerics/anderson_acceleration.h"

#include <Eigen/Dense>

#include <limits>
#include <utility>

namespace flatcut {

namespace {

using ConstVector = Eigen::Map<const Eigen::VectorXd>;
using Vector = Eigen::Map<Eigen::VectorXd>;

ConstVector view(std::span<const double> values) { return {values.data(), static_cast<Eigen::Index>(values.size())}; }
Vector view(std::span<double> values) { return {values.data(), static_cast<Eigen::Index>(values.size())}; }

}  // namespace

AndersonAcceleration::AndersonAcceleration(std::size_t size, std::size_t history)
    : size_(size), history_(history), g_changes_(size * history), residual_changes_(size * history),
      previous_g_(size), previous_residual_(size), residual_(size) {}

bool AndersonAcceleration::accelerate(std::span<const double> x, std::span<const double> g, std::span<double> accelerated) {
  const auto rows = static_cast<Eigen::Index>(size_), columns = static_cast<Eigen::Index>(history_);
  Eigen::Map<Eigen::MatrixXd> g_changes(g_changes_.data(), rows, columns), residual_changes(residual_changes_.data(), rows, columns);
  Vector residual = view(std::span<double>(residual_));
  residual = view(g) - view(x);
  Vector previous_g = view(std::span<double>(previous_g_)), previous_residual = view(std::span<double>(previous_residual_));
  if (steps_++ > 0) {
    const auto column = static_cast<Eigen::Index>(stored_ < history_ ? stored_++ : std::exchange(oldest_, (oldest_ + 1) % history_));
    g_changes.col(column) = view(g) - previous_g;
    residual_changes.col(column) = residual - previous_residual;
  }
  previous_g = view(g);
  previous_residual = residual;
  if (stored_ == 0) return false;
  const auto dg = g_changes.leftCols(static_cast<Eigen::Index>(stored_));
  const auto dr = residual_changes.leftCols(static_cast<Eigen::Index>(stored_));
  Eigen::MatrixXd normal = dr.transpose() * dr;
  // A touch of regularisation for nearly parallel residual changes.
  normal.diagonal().array() += 1e-12 * normal.trace() + std::numeric_limits<double>::min();
  const Eigen::VectorXd theta = normal.ldlt().solve(dr.transpose() * residual);
  view(accelerated) = view(g) - dg * theta;
  return true;
}

}  // namespace flatcut
