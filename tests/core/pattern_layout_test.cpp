// The layout (pattern_layout.h) turning each piece so that its grain runs along y: a cylinder cut along
// a generator, its axis the grain, lies with the axis on y and no spread; a spherical cap's grain lands
// on y as summed over its faces, with the spread its curvature gives; two plates with a grain each; the
// principal axis without one; and each grain that is wrong named.
#include "core/pattern/pattern_layout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analytic_meshes.h"
#include "core/pipeline/flatten_pipeline.h"
#include "expect_error.h"

namespace flatcut {
namespace {

// The angle, in degrees, of `direction`'s image summed over the piece's faces by area (as the layout
// sums it) from the pattern's y axis.
double grain_angle_degrees(const FlattenJobResult& result, std::uint32_t piece, const Vec3& direction) {
  const OpenedMesh& opened = result.cut.opened;
  double sx = 0.0, sy = 0.0;
  for (std::size_t f = 0; f < opened.faces.size(); ++f) {
    if (opened.piece[f] != piece) continue;
    const auto& c = opened.faces[f];
    const Vec3 e1 = minus(result.positions[c[1]], result.positions[c[0]]), e2 = minus(result.positions[c[2]], result.positions[c[0]]);
    const Vec2& q0 = result.flattening.uv[c[0]];
    const Vec2 f1{result.flattening.uv[c[1]][0] - q0[0], result.flattening.uv[c[1]][1] - q0[1]};
    const Vec2 f2{result.flattening.uv[c[2]][0] - q0[0], result.flattening.uv[c[2]][1] - q0[1]};
    const double g11 = dot(e1, e1), g12 = dot(e1, e2), g22 = dot(e2, e2), det = g11 * g22 - g12 * g12;
    const double r1 = dot(e1, direction), r2 = dot(e2, direction);
    const double a = (g22 * r1 - g12 * r2) / det, b = (g11 * r2 - g12 * r1) / det;
    const double area = 0.5 * doubled_area(result.positions[c[0]], result.positions[c[1]], result.positions[c[2]]);
    sx += area * (a * f1[0] + b * f2[0]);
    sy += area * (a * f1[1] + b * f2[1]);
  }
  return std::atan2(-sx, sy) * 180.0 / std::numbers::pi;
}

TEST(PatternLayout, ACylindersAxisAsGrainLiesAlongYWithNoSpread) {
  constexpr int rings = 8, sides = 24;
  FlattenJobOptions options;
  GivenSeam generator;
  for (int r = 0; r <= rings; ++r) generator.push_back({static_cast<std::uint64_t>(r * sides), {}});
  options.cut.given_seams = {generator};
  options.automatic_cuts = false;
  options.grain = {{std::nullopt, {0.0, 0.0, 3.0}}};
  const FlattenJobResult result = run_flatten_job(testing::open_cylinder(rings, sides, 1.0, 2.0).polygon_soup(), options);
  ASSERT_EQ(result.piece_reports.size(), 1u);
  const PieceGrain& grain = result.piece_reports[0].grain;
  EXPECT_TRUE(grain.given);
  EXPECT_FALSE(grain.face);
  EXPECT_LT(grain.spread_degrees, 0.01);
  EXPECT_LT(std::abs(grain_angle_degrees(result, 0, {0.0, 0.0, 1.0})), 1e-6);
  // The cylinder unrolls isometrically with its axis on y: every vertex's y is its height, up to one
  // offset (to the unrolling's accuracy, a thousandth).
  const std::uint32_t origin = result.cut.opened.faces[0][0];
  for (std::uint32_t v = 0; v < result.flattening.uv.size(); ++v) {
    EXPECT_NEAR(result.flattening.uv[v][1] - result.flattening.uv[origin][1], result.positions[v][2] - result.positions[origin][2], 2e-3)
        << "vertex " << v;
  }
}

TEST(PatternLayout, ACapsGrainLandsOnYWithTheSpreadItsCurvatureGives) {
  FlattenJobOptions options;
  options.grain = {{std::nullopt, {1.0, 0.0, 0.0}}};
  const FlattenJobResult result = run_flatten_job(testing::spherical_cap(16).polygon_soup(), options);
  for (std::uint32_t p = 0; p < result.piece_reports.size(); ++p) {
    const PieceGrain& grain = result.piece_reports[p].grain;
    EXPECT_TRUE(grain.given);
    EXPECT_LT(std::abs(grain_angle_degrees(result, p, {1.0, 0.0, 0.0})), 1.0) << "piece " << p;
    EXPECT_GT(grain.spread_degrees, 0.1) << "piece " << p;  // the sphere turns the direction across the cap
    EXPECT_LT(grain.spread_degrees, 30.0) << "piece " << p;
  }
}

TEST(PatternLayout, EachPieceTakesItsOwnGrainOrTheOneForAll) {
  // Two unit squares apart in the plane z = 0 (faces 0-1 and 2-3): the first by face 1 along (1, 1, 0),
  // the other by the direction for all, (0, 1, 0).
  testing::Soup soup;
  for (double x0 : {0.0, 3.0}) {
    const auto a = soup.add({x0, 0, 0}), b = soup.add({x0 + 1, 0, 0}), c = soup.add({x0 + 1, 1, 0}), d = soup.add({x0, 1, 0});
    soup.faces.push_back({a, b, c});
    soup.faces.push_back({a, c, d});
  }
  FlattenJobOptions options;
  options.grain = {{std::nullopt, {0.0, 1.0, 0.0}}, {1, {1.0, 1.0, 0.0}}};
  const FlattenJobResult result = run_flatten_job(soup.polygon_soup(), options);
  ASSERT_EQ(result.piece_reports.size(), 2u);
  for (std::uint32_t p = 0; p < 2; ++p) {
    const PieceGrain& grain = result.piece_reports[p].grain;
    ASSERT_TRUE(grain.given);
    const bool first = result.cut.opened.piece[0] == p;
    EXPECT_EQ(grain.face, first ? std::optional<std::uint32_t>(1) : std::nullopt);
    EXPECT_LT(std::abs(grain_angle_degrees(result, p, first ? Vec3{1.0, 1.0, 0.0} : Vec3{0.0, 1.0, 0.0})), 1e-6);
    EXPECT_LT(grain.spread_degrees, 1e-6);
  }
}

TEST(PatternLayout, WithoutAGrainThePrincipalAxisRunsAlongY) {
  // A 4 x 1 strip, given turned by 60 degrees about z, lies along y.
  testing::Soup strip = testing::strip(8, 4.0, 1.0);
  const double c = std::cos(std::numbers::pi / 3), s = std::sin(std::numbers::pi / 3);
  for (Vec3& p : strip.vertices) p = {c * p[0] - s * p[1], s * p[0] + c * p[1], p[2]};
  const FlattenJobResult result = run_flatten_job(strip.polygon_soup(), {});
  ASSERT_EQ(result.piece_reports.size(), 1u);
  EXPECT_FALSE(result.piece_reports[0].grain.given);
  double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
  for (const Vec2& q : result.flattening.uv) {
    min_x = std::min(min_x, q[0]), max_x = std::max(max_x, q[0]), min_y = std::min(min_y, q[1]), max_y = std::max(max_y, q[1]);
  }
  EXPECT_NEAR(max_x - min_x, 1.0, 1e-6);
  EXPECT_NEAR(max_y - min_y, 4.0, 1e-6);
}

TEST(PatternLayout, AGrainNormalToThePieceIsLaidByItsPrincipalAxisAndSaysSo) {
  FlattenJobOptions options;
  options.grain = {{std::nullopt, {0.0, 0.0, 1.0}}};
  const FlattenJobResult result = run_flatten_job(testing::strip(8, 4.0, 1.0).polygon_soup(), options);
  ASSERT_EQ(result.piece_reports.size(), 1u);
  EXPECT_FALSE(result.piece_reports[0].grain.given);
  EXPECT_TRUE(result.piece_reports[0].grain.normal_to_piece);
}

TEST(PatternLayout, EachGrainThatIsWrongIsNamed) {
  const PolygonSoup strip = testing::strip(8, 4.0, 1.0).polygon_soup();
  FlattenJobOptions options;
  options.grain = {{std::nullopt, {1.0, 0.0, 0.0}}, {16, {1.0, 0.0, 0.0}}};
  testing::expect_error([&] { (void)run_flatten_job(strip, options); }, "invalid-parameter",
                        "grain: item 1: face 16 does not exist (the mesh has 16 faces)");
  options.grain = {{std::nullopt, {0.0, 0.0, 0.0}}};
  testing::expect_error([&] { (void)run_flatten_job(strip, options); }, "invalid-parameter", "grain: item 0: the direction has no length");
}

}  // namespace
}  // namespace flatcut
