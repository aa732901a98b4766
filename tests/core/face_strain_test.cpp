// Face strain on layouts whose singular values are known: an isometry, uniform stretch and shrink, a
// shear, a mirror; and the per-piece figures on faces of known areas.
#include "core/pattern/face_strain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "analytic_meshes.h"
#include "core/pipeline/cut_pipeline.h"

namespace flatcut {
namespace {

class FaceStrain : public ::testing::Test {
 protected:
  // A flat 4 x 4 grid over [0, 1]^2, one piece.
  FaceStrain() : job(run_cut_job(testing::height_field(4, 1.0, [](double, double) { return 0.0; }).polygon_soup())) {
    for (std::uint32_t v : job.opened.source_vertex) positions.push_back(job.graph.positions[v]);
  }

  std::vector<double> strain_of(const std::function<Vec2(const Vec3&)>& map) const {
    std::vector<Vec2> uv;
    for (const Vec3& p : positions) uv.push_back(map(p));
    return face_strain(job.opened, positions, uv);
  }

  CutJobResult job;
  std::vector<Vec3> positions;
};

TEST_F(FaceStrain, IsZeroForARotation) {
  const double c = std::cos(0.7), s = std::sin(0.7);
  for (double strain : strain_of([&](const Vec3& p) { return Vec2{c * p[0] - s * p[1] + 3, s * p[0] + c * p[1]}; })) {
    EXPECT_NEAR(strain, 0.0, 1e-12);
  }
}

TEST_F(FaceStrain, IsTheLargestStretchOrShrink) {
  // Stretched by 10 % along x: s1 = 1.1, s2 = 1.
  for (double strain : strain_of([](const Vec3& p) { return Vec2{1.1 * p[0], p[1]}; })) EXPECT_NEAR(strain, 0.1, 1e-12);
  // Shrunk by 20 % along y: s2 = 0.8.
  for (double strain : strain_of([](const Vec3& p) { return Vec2{p[0], 0.8 * p[1]}; })) EXPECT_NEAR(strain, 0.2, 1e-12);
  // 5 % larger both ways and 30 % shorter one way: the shrink decides.
  for (double strain : strain_of([](const Vec3& p) { return Vec2{1.05 * p[0], 0.7 * p[1]}; })) EXPECT_NEAR(strain, 0.3, 1e-12);
  // A shear x += 0.5 y: singular values (sqrt(17) +- 1) / 4.
  const double s1 = (std::sqrt(17.0) + 1) / 4;
  for (double strain : strain_of([](const Vec3& p) { return Vec2{p[0] + 0.5 * p[1], p[1]}; })) EXPECT_NEAR(strain, s1 - 1, 1e-12);
}

// A woven fabric's strain: the grid stretched 2 % along x and 5 % along y, turned by 0.3 rad in the
// pattern. With the grain along x the warp strain is 0.02 and the weft 0.05, along y the other way
// round; a grain at 45 degrees sees both fibres stretched alike. Without a given grain the piece's
// principal axis is the grain.
TEST_F(FaceStrain, FabricStrainIsTheStretchAlongAndAcrossTheGrain) {
  const double c = std::cos(0.3), s = std::sin(0.3);
  std::vector<Vec2> uv;
  for (const Vec3& p : positions) uv.push_back({c * 1.02 * p[0] - s * 1.05 * p[1], s * 1.02 * p[0] + c * 1.05 * p[1]});
  const auto fabric_with = [&](std::optional<Vec3> grain) {
    const std::vector<std::optional<Vec3>> grains(job.opened.pieces.size(), grain);
    return fabric_strain(job.opened, positions, uv, grains);
  };
  const FabricStrain along_x = fabric_with(Vec3{2.0, 0.0, 0.0});
  for (std::size_t f = 0; f < job.opened.faces.size(); ++f) {
    EXPECT_NEAR(along_x.warp[f], 0.02, 1e-12);
    EXPECT_NEAR(along_x.weft[f], 0.05, 1e-12);
  }
  const FabricStrain along_y = fabric_with(Vec3{0.0, -1.0, 0.0});
  for (std::size_t f = 0; f < job.opened.faces.size(); ++f) {
    EXPECT_NEAR(along_y.warp[f], 0.05, 1e-12);
    EXPECT_NEAR(along_y.weft[f], 0.02, 1e-12);
  }
  const FabricStrain diagonal = fabric_with(Vec3{1.0, 1.0, 0.0});
  const double stretch = std::sqrt(0.5 * (1.02 * 1.02 + 1.05 * 1.05)) - 1.0;
  for (std::size_t f = 0; f < job.opened.faces.size(); ++f) {
    EXPECT_NEAR(diagonal.warp[f], stretch, 1e-12);
    EXPECT_NEAR(diagonal.weft[f], stretch, 1e-12);
  }
  // The square grid has no principal axis of its own: stretched, its layout's longer side (y, 5 %)
  // becomes it, and the fibre mapped onto it is the 3D y fibre.
  const FabricStrain by_axis = fabric_with(std::nullopt);
  for (std::size_t f = 0; f < job.opened.faces.size(); ++f) {
    EXPECT_NEAR(by_axis.warp[f], 0.05, 1e-9);
    EXPECT_NEAR(by_axis.weft[f], 0.02, 1e-9);
  }
  // A grain normal to the flat piece: the isotropic strain both ways.
  const FabricStrain normal = fabric_with(Vec3{0.0, 0.0, 1.0});
  for (std::size_t f = 0; f < job.opened.faces.size(); ++f) EXPECT_NEAR(normal.warp[f], 0.05, 1e-12);
}

TEST_F(FaceStrain, ExceedsOneForAMirroredFace) {
  for (double strain : strain_of([](const Vec3& p) { return Vec2{-p[0], p[1]}; })) EXPECT_NEAR(strain, 2.0, 1e-12);
}

TEST_F(FaceStrain, PieceFiguresWeighTheFacesByArea) {
  // Stretch only the faces of the left quarter (x < 0.25) by 10 %: a quarter of the area at 0.1.
  std::vector<double> strain(job.opened.faces.size(), 0.0);
  for (std::size_t f = 0; f < strain.size(); ++f) {
    double x = 0;
    for (std::uint32_t v : job.opened.faces[f]) x += positions[v][0] / 3;
    if (x < 0.25) strain[f] = 0.1;
  }
  const std::vector<PieceStrain> pieces = piece_strain(job.opened, positions, strain, 0.99, 0.05);
  ASSERT_EQ(pieces.size(), 1u);
  EXPECT_NEAR(pieces[0].area, 1.0, 1e-12);
  EXPECT_NEAR(pieces[0].share_over_bound, 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(pieces[0].largest, 0.1);
  EXPECT_DOUBLE_EQ(pieces[0].at_quantile, 0.1);  // 99 % of the area reaches into the stretched quarter
  EXPECT_DOUBLE_EQ(piece_strain(job.opened, positions, strain, 0.75, 0.05)[0].at_quantile, 0.0);
  EXPECT_DOUBLE_EQ(piece_strain(job.opened, positions, strain, 0.76, 0.05)[0].at_quantile, 0.1);
}

}  // namespace
}  // namespace flatcut
