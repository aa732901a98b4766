// Strain cuts on a flat square with a strain field laid on by hand: sources only over the bound and
// in the pieces asked for, farthest from the cut first, spread apart, within the budget, none too short
// to sew, each a path of mesh edges from its source to the boundary.
#include "core/cut/strain_cuts.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "analytic_meshes.h"
#include "core/pipeline/cut_pipeline.h"

namespace flatcut {
namespace {

class StrainCuts : public ::testing::Test {
 protected:
  StrainCuts() : job(run_cut_job(testing::height_field(20, 1.0, [](double, double) { return 0.0; }).polygon_soup())) {}

  // Per face, strain(x, y) at its centre.
  std::vector<double> field(const std::function<double(double, double)>& strain) const {
    std::vector<double> out;
    for (const auto& face : job.graph.faces) {
      double x = 0, y = 0;
      for (std::uint32_t v : face) x += job.graph.positions[v][0] / 3, y += job.graph.positions[v][1] / 3;
      out.push_back(strain(x, y));
    }
    return out;
  }

  CutJobResult job;
};

TEST_F(StrainCuts, CutFromTheFarthestStrainedVertexToTheBoundary) {
  // Strained in a disk of radius 0.2 about the centre.
  const std::vector<double> strain = field([](double x, double y) { return std::hypot(x - 0.5, y - 0.5) < 0.2 ? 0.3 : 0.0; });
  CutGraph cut = job.cut;
  ASSERT_EQ(add_strain_cuts(job.graph, job.opened, strain, {true}, cut, {.bound = 0.05, .budget = 8}), 1u);
  const Seam& seam = cut.seams.back();
  EXPECT_EQ(seam.reason, SeamReason::strain);
  // From the centre (the strained vertex farthest from the rim) straight to the rim: 0.5 long.
  const Vec3& source = job.graph.positions[seam.vertex];
  EXPECT_NEAR(source[0], 0.5, 1e-12);
  EXPECT_NEAR(source[1], 0.5, 1e-12);
  EXPECT_EQ(seam.vertices.front(), seam.vertex);
  EXPECT_TRUE(job.graph.boundary_vertex[seam.vertices.back()]);
  double length = 0.0;
  for (std::size_t i = 0; i + 1 < seam.vertices.size(); ++i) {
    const std::uint32_t edge = job.graph.edge_between(seam.vertices[i], seam.vertices[i + 1]);
    ASSERT_NE(edge, no_edge);
    EXPECT_TRUE(cut.seam_edge[edge]);
    length += job.graph.edge_length[edge];
  }
  EXPECT_NEAR(length, 0.5, 1e-12);
  // One cut: the rest of the disk lies within the spacing (a quarter of the piece's side) of it.
}

TEST_F(StrainCuts, SpreadsTheRoundsCutsApartWithinTheBudget) {
  // Strained along a band across the middle: sources along it, a quarter of the side apart at least.
  const std::vector<double> strain = field([](double, double y) { return std::abs(y - 0.5) < 0.15 ? 0.3 : 0.0; });
  CutGraph cut = job.cut;
  const std::size_t added = add_strain_cuts(job.graph, job.opened, strain, {true}, cut, {.bound = 0.05, .budget = 8});
  ASSERT_GE(added, 2u);
  // Each source at least the spacing (a quarter of the side, along edges, which the grid's diagonals
  // keep within a tenth of the straight distance) from every earlier cut of the round.
  for (std::size_t later = cut.seams.size() - added + 1; later < cut.seams.size(); ++later) {
    const Vec3& source = job.graph.positions[cut.seams[later].vertex];
    for (std::size_t earlier = cut.seams.size() - added; earlier < later; ++earlier) {
      for (std::uint32_t v : cut.seams[earlier].vertices) {
        const Vec3& p = job.graph.positions[v];
        EXPECT_GE(std::hypot(p[0] - source[0], p[1] - source[1]), 0.25 / 1.1);
      }
    }
  }
  CutGraph budgeted = job.cut;
  EXPECT_EQ(add_strain_cuts(job.graph, job.opened, strain, {true}, budgeted, {.bound = 0.05, .budget = 1}), 1u);
}

// A cut shorter than min_length of its piece's diameter (the unit square's: 1.41) is a dart too short
// to sew: strained one grid step (0.05) from the rim, the cuts are 0.05 long, made at a share of 0.02
// (0.028) and not at 0.1 (0.14).
TEST_F(StrainCuts, MakesNoDartShorterThanTheLeastLength) {
  const std::vector<double> strain = field([](double x, double) { return x < 0.06 ? 0.3 : 0.0; });
  CutGraph cut = job.cut;
  EXPECT_GT(add_strain_cuts(job.graph, job.opened, strain, {true}, cut, {.bound = 0.05, .budget = 8, .min_length = 0.02}), 0u);
  CutGraph none = job.cut;
  EXPECT_EQ(add_strain_cuts(job.graph, job.opened, strain, {true}, none, {.bound = 0.05, .budget = 8, .min_length = 0.1}), 0u);
  EXPECT_EQ(none.seams.size(), job.cut.seams.size());
}

TEST_F(StrainCuts, LeavesAPieceUnderTheBoundOrNotAskedFor) {
  const std::vector<double> strain = field([](double, double) { return 0.04; });
  CutGraph cut = job.cut;
  EXPECT_EQ(add_strain_cuts(job.graph, job.opened, strain, {true}, cut, {.bound = 0.05, .budget = 8}), 0u);
  const std::vector<double> high = field([](double, double) { return 0.5; });
  EXPECT_EQ(add_strain_cuts(job.graph, job.opened, high, {false}, cut, {.bound = 0.05, .budget = 8}), 0u);
  EXPECT_EQ(cut.seams.size(), job.cut.seams.size());
}

}  // namespace
}  // namespace flatcut
