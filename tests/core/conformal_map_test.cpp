// The conformal map of a piece: a similarity (so, scaled to the piece's area, an isometry) where the
// piece is flat, counter-clockwise and flip-free where it is curved, and at the piece's 3D area.
#include "core/flatten/conformal_map.h"

#include <gtest/gtest.h>

#include "analytic_meshes.h"
#include "core/pattern/face_strain.h"
#include "core/pipeline/cut_pipeline.h"

namespace flatcut {
namespace {

using flattening::PieceLayout;

struct MappedPiece {
  CutJobResult job;
  std::vector<Vec3> positions;
  std::vector<Vec2> uv;
  double area_2d = 0.0, area_3d = 0.0;
  std::size_t flipped = 0;
};

MappedPiece map_whole(const testing::Soup& soup) {
  MappedPiece m{run_cut_job(soup.polygon_soup()), {}, {}};
  for (std::uint32_t v : m.job.opened.source_vertex) m.positions.push_back(m.job.graph.positions[v]);
  std::vector<std::uint32_t> faces(m.job.opened.faces.size());
  for (std::uint32_t f = 0; f < faces.size(); ++f) faces[f] = f;
  PieceLayout layout(m.job.opened, m.positions, faces);
  EXPECT_TRUE(flattening::conformal_map(layout));
  m.uv.assign(m.positions.size(), {0.0, 0.0});
  layout.put_layout(m.uv);
  for (std::size_t f = 0; f < layout.faces().size(); ++f) {
    const double a = layout.signed_area(layout.uv, layout.faces()[f]);
    m.area_2d += a;
    m.area_3d += layout.rest_areas()[f];
    m.flipped += a <= 0 ? 1 : 0;
  }
  return m;
}

TEST(ConformalMap, LaysAFlatPieceOutUndistorted) {
  // A flat square with its columns spaced unevenly, so that the placement is not the grid's own.
  const MappedPiece m = map_whole(testing::height_field(12, 2.0, [](double, double) { return 0.0; },
                                                        [](double t) { return t * t; }));
  EXPECT_EQ(m.flipped, 0u);
  EXPECT_NEAR(m.area_2d, m.area_3d, 1e-9 * m.area_3d);
  for (double strain : face_strain(m.job.opened, m.positions, m.uv)) EXPECT_NEAR(strain, 0.0, 1e-8);
}

TEST(ConformalMap, KeepsACurvedPieceCounterClockwiseAtItsArea) {
  const MappedPiece m = map_whole(testing::height_field(16, 1.0, [](double x, double y) {
    return 0.8 * (x - 0.5) * (x - 0.5) - 0.5 * (y - 0.5) * (y - 0.5);
  }));
  EXPECT_EQ(m.flipped, 0u);
  EXPECT_NEAR(m.area_2d, m.area_3d, 1e-9 * m.area_3d);
  // A saddle this shallow bends little: conformal, no face strains much.
  double largest = 0.0;
  for (double strain : face_strain(m.job.opened, m.positions, m.uv)) largest = std::max(largest, strain);
  EXPECT_LT(largest, 0.15);
  EXPECT_GT(largest, 0.001);
}

}  // namespace
}  // namespace flatcut
