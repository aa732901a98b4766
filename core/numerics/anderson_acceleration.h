// Anderson acceleration of a fixed-point iteration x -> G(x) (Peng et al., "Anderson acceleration for
// geometry optimization and physics simulation", SIGGRAPH 2018): the next iterate combines the last
// few values of G so as to cancel their residuals G(x) - x. Local-global minimisers converge linearly
// and slowly on curved pieces, their error left in the smoothest modes; the combination reaches past
// it. It guarantees nothing by itself: the caller keeps an accelerated iterate only if it lowers its
// energy, so that the energy still falls monotonically.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "core/platform/huge_pages.h"

namespace flatcut {

class AndersonAcceleration {
 public:
  // size: unknowns of an iterate; history: how many of the last steps the combination spans.
  AndersonAcceleration(std::size_t size, std::size_t history);

  // Records the step x -> g = G(x) and writes into `accelerated` the combination of the recorded
  // values of G whose residuals cancel best (least squares). False on the first step, which
  // has no earlier step to combine with: `accelerated` is untouched.
  bool accelerate(std::span<const double> x, std::span<const double> g, std::span<double> accelerated);

 private:
  std::size_t size_, history_;
  // The last changes of G and of the residual between consecutive steps, as columns of a ring (in
  // huge pages: a large piece's history takes tens of megabytes, written once per step).
  HugePageVector<double> g_changes_, residual_changes_;
  std::vector<double> previous_g_, previous_residual_, residual_;
  std::size_t steps_ = 0, stored_ = 0, oldest_ = 0;
};

}  // namespace flatcut
