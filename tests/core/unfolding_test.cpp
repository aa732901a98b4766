// As-rigid-as-possible steps on a spherical cap: they converge to one layout, and with Anderson
// acceleration they get there in several times fewer steps.
#include "core/flatten/unfolding.h"

#include <gtest/gtest.h>

#include "analytic_meshes.h"
#include "core/flatten/conformal_map.h"
#include "core/pipeline/cut_pipeline.h"

namespace flatcut {
namespace {

using flattening::PieceLayout;

class Unfolding : public ::testing::Test {
 protected:
  Unfolding()
      : job(run_cut_job(testing::spherical_cap(24).polygon_soup())) {
    for (std::uint32_t v : job.opened.source_vertex) positions.push_back(job.graph.positions[v]);
    for (std::uint32_t f = 0; f < job.opened.faces.size(); ++f) faces.push_back(f);
  }

  // The layout after `steps` from the conformal map.
  std::vector<Vec2> after(int steps, bool accelerated) const {
    PieceLayout layout(job.opened, positions, faces);
    EXPECT_TRUE(flattening::conformal_map(layout));
    EXPECT_FALSE(flattening::unfold(layout, steps, false, accelerated).solver_failed);
    return layout.uv;
  }

  // The largest difference of an edge's length between two layouts: the steps hold one vertex, not
  // the turn about it, which the energy does not see.
  double farthest(const std::vector<Vec2>& a, const std::vector<Vec2>& b) const {
    PieceLayout layout(job.opened, positions, faces);
    double d = 0.0;
    for (const auto& face : layout.faces()) {
      for (std::size_t k = 0; k < 3; ++k) {
        const std::uint32_t i = face[k], j = face[(k + 1) % 3];
        d = std::max(d, std::abs(distance(a[i], a[j]) - distance(b[i], b[j])));
      }
    }
    return d;
  }

  CutJobResult job;
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> faces;
};

TEST_F(Unfolding, AccelerationReachesTheFixedPointInFewerSteps) {
  const std::vector<Vec2> converged = after(3000, false);
  EXPECT_LT(farthest(after(2000, true), converged), 1e-6);
  // 100 steps: 1.0e-6 plain, 1.1e-7 accelerated (plain needs about 1,000 for that).
  const double plain = farthest(after(100, false), converged), accelerated = farthest(after(100, true), converged);
  EXPECT_LT(accelerated, 0.25 * plain) << "plain " << plain << ", accelerated " << accelerated;
}

}  // namespace
}  // namespace flatcut
