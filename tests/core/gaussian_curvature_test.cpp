#include "core/cut/gaussian_curvature.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>

#include "analytic_meshes.h"
#include "core/mesh/intake.h"

namespace flatcut {
namespace {

MeshGraph graph_of(const testing::Soup& soup) { return build_mesh_graph(build_mesh(soup.polygon_soup()).mesh); }

TEST(GaussianCurvature, FlatPatchHasNone) {
  const MeshGraph graph = graph_of(testing::height_field(10, 1.0, [](double, double) { return 0.0; }));
  for (double k : gaussian_curvature(graph)) EXPECT_EQ(k, 0.0);
}

TEST(GaussianCurvature, ConeApexCarriesAllTheDeficit) {
  const MeshGraph graph = graph_of(testing::cone(6, 12, 1.0, 1.0));
  const std::vector<double> kappa = gaussian_curvature(graph);
  // Vertex 0 is the apex; every other interior vertex lies where planar sectors meet.
  EXPECT_GT(kappa[0], 0.0);
  for (std::size_t v = 1; v < kappa.size(); ++v) EXPECT_EQ(kappa[v], 0.0) << "vertex " << v;
  // Its deficit is 2*pi minus the apex angles of the 12 sector triangles.
  const double slant = std::sqrt(1.0 / 36 + 1.0 / 36);  // apex to first ring: radius 1/6, drop 1/6
  const double chord = 2 * (1.0 / 6) * std::sin(std::numbers::pi / 12);
  const double apex_angle = 2 * std::asin(chord / 2 / slant);
  const double area = 12 * 0.5 * slant * slant * std::sin(apex_angle);
  EXPECT_NEAR(kappa[0], (2 * std::numbers::pi - 12 * apex_angle) / (area / 3), 1e-9);
}

TEST(GaussianCurvature, BoundaryVerticesCountZero) {
  const MeshGraph graph = graph_of(testing::height_field(8, 1.0, [](double x, double y) { return x * x + y * y; }));
  const std::vector<double> kappa = gaussian_curvature(graph);
  for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) {
    if (graph.boundary_vertex[v]) {
      EXPECT_EQ(kappa[v], 0.0);
    } else {
      EXPECT_GT(kappa[v], 0.0);
    }
  }
}

TEST(GaussianCurvature, SaddleIsNegative) {
  const MeshGraph graph = graph_of(testing::height_field(8, 2.0, [](double x, double y) { return 0.3 * ((x - 1) * (x - 1) - (y - 1) * (y - 1)); }));
  const std::vector<double> kappa = gaussian_curvature(graph);
  double most_negative = 0.0;
  for (std::uint32_t v = 0; v < graph.vertex_count(); ++v) {
    if (!graph.boundary_vertex[v]) {
      EXPECT_LE(kappa[v], 0.0);
      most_negative = std::min(most_negative, kappa[v]);
    }
  }
  // Not merely zero: the surface's Gaussian curvature at its centre is -4 * 0.3^2 = -0.36.
  EXPECT_LT(most_negative, -0.1);
}

TEST(GaussianCurvature, ClosedSurfaceDeficitsSumToFourPi) {
  // Gauss-Bonnet: the deficits (kappa times a third of the area) of a sphere-like surface sum to 4*pi.
  const MeshGraph graph = graph_of(testing::symmetric_cube());
  const std::vector<double> kappa = gaussian_curvature(graph);
  std::vector<double> third_area(graph.vertex_count(), 0.0);
  for (const auto& f : graph.faces) {
    const Vec3 &a = graph.positions[f[0]], &b = graph.positions[f[1]], &c = graph.positions[f[2]];
    const Vec3 u{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const double area = 0.5 * std::hypot(u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]);
    for (auto v : f) third_area[v] += area / 3;
  }
  double total = 0.0;
  for (std::size_t v = 0; v < kappa.size(); ++v) total += kappa[v] * third_area[v];
  EXPECT_NEAR(total, 4 * std::numbers::pi, 1e-9);
  // The 8 corners have deficit pi/2 each; the face centres and edge midpoints none.
  int corners = 0;
  for (std::size_t v = 0; v < kappa.size(); ++v) corners += kappa[v] > 0 ? 1 : 0;
  EXPECT_EQ(corners, 8);
}

}  // namespace
}  // namespace flatcut
