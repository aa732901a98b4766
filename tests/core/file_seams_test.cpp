// The seams a file carries (file_seams.h, seams_from): a cylinder whose texture wraps with a seam along
// one generator, a strip in two groups, the files that give nothing to read, and the developer set's
// t-shirt, whose pieces come out as the charts of its own sewing pattern.
#include "core/cut/file_seams.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <numbers>
#include <sstream>

#include "analytic_meshes.h"
#include "core/io/mesh_reader.h"
#include "core/io/obj_reader.h"
#include "core/mesh/union_find.h"
#include "core/pipeline/flatten_pipeline.h"
#include "expect_error.h"

namespace flatcut {
namespace {

using testing::count_seams;

constexpr int rings = 6, sides = 20;

// An open cylinder as OBJ whose texture is the unrolled rectangle: column s of vt is at u = s / sides,
// so the faces of the last column name vt column `sides` where those of the first name 0: the chart's
// seam runs along the generator at side 0.
std::string wrapped_cylinder() {
  std::ostringstream obj;
  for (int r = 0; r <= rings; ++r) {
    for (int s = 0; s < sides; ++s) {
      const double a = 2 * std::numbers::pi * s / sides;
      obj << "v " << std::cos(a) << " " << std::sin(a) << " " << 2.0 * r / rings << "\n";
    }
  }
  for (int r = 0; r <= rings; ++r) {
    for (int s = 0; s <= sides; ++s) obj << "vt " << double(s) / sides << " " << double(r) / rings << "\n";
  }
  const auto v = [](int r, int s) { return r * sides + s % sides + 1; };
  const auto t = [](int r, int s) { return r * (sides + 1) + s + 1; };
  for (int r = 0; r < rings; ++r) {
    for (int s = 0; s < sides; ++s) {
      obj << "f " << v(r, s) << "/" << t(r, s) << " " << v(r, s + 1) << "/" << t(r, s + 1) << " " << v(r + 1, s + 1) << "/" << t(r + 1, s + 1) << "\n";
      obj << "f " << v(r, s) << "/" << t(r, s) << " " << v(r + 1, s + 1) << "/" << t(r + 1, s + 1) << " " << v(r + 1, s) << "/" << t(r + 1, s) << "\n";
    }
  }
  return obj.str();
}

TEST(FileSeams, ACylinderWhoseTextureWrapsIsCutAlongItsTexturesSeam) {
  FlattenJobOptions options;
  options.cut.seams_from = SeamsFrom::uv;
  options.automatic_cuts = false;
  const FlattenJobResult result = run_flatten_job(read_obj(wrapped_cylinder()), options);
  ASSERT_EQ(result.cut.cut.seams.size(), 1u);
  EXPECT_EQ(result.cut.cut.seams[0].reason, SeamReason::file);
  std::vector<std::uint32_t> generator;
  for (int r = 0; r <= rings; ++r) generator.push_back(static_cast<std::uint32_t>(r * sides));
  std::vector<std::uint32_t> cut = result.cut.cut.seams[0].vertices;
  if (cut.front() != generator.front()) std::reverse(cut.begin(), cut.end());
  EXPECT_EQ(cut, generator);
  ASSERT_EQ(result.cut.opened.pieces.size(), 1u);
  EXPECT_LT(result.metrics.area_distortion, 1e-3);  // a cylinder unrolls without stretch
  EXPECT_EQ(result.piece_reports[0].status, PieceStatus::converged);
}

TEST(FileSeams, AStripInTwoGroupsIsCutBetweenThem) {
  // Four squares in a row, the first two in group "left", the others in "right" (a material change).
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 3 0 0\nv 4 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\nv 3 1 0\nv 4 1 0\n"
      "g left\nf 1 2 7 6\nf 2 3 8 7\nusemtl other\nf 3 4 9 8\nf 4 5 10 9\n";
  CutJobOptions options;
  options.seams_from = SeamsFrom::groups;
  const CutJobResult result = run_cut_job(read_obj(obj), options);
  ASSERT_EQ(count_seams(result.cut, SeamReason::file), 1u);
  std::vector<std::uint32_t> between = result.cut.seams[0].vertices;
  std::sort(between.begin(), between.end());
  EXPECT_EQ(between, (std::vector<std::uint32_t>{2, 7}));  // the edge x = 2
  EXPECT_EQ(result.opened.pieces.size(), 2u);
  // Without groups, or without texture coordinates, there is nothing to read: refused, saying so.
  options.seams_from = SeamsFrom::uv;
  testing::expect_error([&] { (void)run_cut_job(read_obj(obj), options); }, "invalid-parameter",
                        "seams_from uv: the obj file gives no texture coordinates");
  options.seams_from = SeamsFrom::groups;
  testing::expect_error([&] { (void)run_cut_job(testing::strip(4, 4.0, 1.0).polygon_soup(), options); }, "invalid-parameter",
                        "seams_from groups: the arrays file has no o, g or usemtl statement");
  options.seams_from = SeamsFrom::uv;
  testing::expect_error([&] { (void)run_cut_job(read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/4\n"), options); },
                        "invalid-parameter", "seams_from uv: face 0 (line 5) names texture vertex 4, but the file has 1 vt");
}

// The charts of a soup's texture: polygons that share an edge whose ends have the same vt in both.
std::vector<std::uint32_t> chart_of_polygon(const PolygonSoup& soup) {
  UnionFind charts(static_cast<std::uint32_t>(soup.polygon_count()));
  std::map<std::array<std::int64_t, 4>, std::uint32_t> first_use;  // (a, b, vt at a, vt at b), a < b
  for (std::uint32_t p = 0; p < soup.polygon_count(); ++p) {
    const std::uint64_t begin = soup.polygon_offsets[p], end = soup.polygon_offsets[p + 1];
    for (std::uint64_t c = begin; c < end; ++c) {
      const std::uint64_t d = c + 1 == end ? begin : c + 1;
      std::array<std::int64_t, 4> key{soup.polygon_vertices[c], soup.polygon_vertices[d], soup.corner_textures[c], soup.corner_textures[d]};
      if (key[0] > key[1]) key = {key[1], key[0], key[3], key[2]};
      const auto [at, added] = first_use.emplace(key, p);
      if (!added) charts.unite(p, at->second);
    }
  }
  std::vector<std::uint32_t> chart(soup.polygon_count());
  for (std::uint32_t p = 0; p < soup.polygon_count(); ++p) chart[p] = charts.find(p);
  return chart;
}

// The mesh flattened along its file's own charts only: seams_from uv, no cut of flatcut's own.
FlattenJobResult flatten_along_charts(const PolygonSoup& soup) {
  FlattenJobOptions options;
  options.cut.seams_from = SeamsFrom::uv;
  options.automatic_cuts = false;
  return run_flatten_job(soup, options);
}

// Issue 24's bar: with seams_from uv and no cut of flatcut's own, the t-shirt's pieces are the charts
// of the file's sewing pattern, each the same faces, and flattened with less area distortion than the
// file's own pattern has (0.063, measured after one uniform scale of its vt).
TEST(FileSeams, TheTShirtsPiecesAreItsOwnPatternsCharts) {
  const PolygonSoup soup = read_mesh_file(std::filesystem::path(FLATCUT_TEST_DATA) / "tshirt.obj");
  const FlattenJobResult result = flatten_along_charts(soup);
  const std::vector<std::uint32_t> chart = chart_of_polygon(soup);
  std::map<std::uint32_t, std::uint32_t> piece_of_chart;
  for (std::size_t f = 0; f < result.cut.opened.faces.size(); ++f) {
    const std::uint32_t c = chart[result.cut.intake.mesh.source_face[f]];
    const auto [at, added] = piece_of_chart.emplace(c, result.cut.opened.piece[f]);
    EXPECT_EQ(at->second, result.cut.opened.piece[f]) << "chart " << c << " lies in two pieces";
  }
  EXPECT_EQ(piece_of_chart.size(), 4u);
  EXPECT_EQ(result.cut.opened.pieces.size(), 4u);  // and no piece holds two charts
  EXPECT_EQ(count_seams(result.cut.cut, SeamReason::strain) + count_seams(result.cut.cut, SeamReason::overlap), 0u);
  EXPECT_LT(result.metrics.area_distortion, 0.063);
  EXPECT_EQ(result.metrics.flipped_triangles, 0u);
}

// The longsleeve's 19 charts with its 102 edges of three or more faces: with seams_from uv the faces
// there are paired along the file's own charts first (IntakeOptions::pair_by_texture), so each chart
// stays whole but for 4 tabs, single triangles glued to another chart by two edges and to their own
// by a third that two other faces share, which no manifold pairing keeps on (they were 39 pieces
// paired by angles alone). Every piece lies within one chart, and no cut of flatcut's own is made.
TEST(FileSeams, TheLongsleevesChartsStayWholeButForItsGluedTabs) {
  const PolygonSoup soup = read_mesh_file(std::filesystem::path(FLATCUT_TEST_DATA) / "longsleeve.obj");
  const FlattenJobResult result = flatten_along_charts(soup);
  const std::vector<std::uint32_t> chart = chart_of_polygon(soup);
  std::map<std::uint32_t, std::uint32_t> chart_of_piece;
  std::map<std::uint32_t, std::size_t> faces_of_piece;
  for (std::size_t f = 0; f < result.cut.opened.faces.size(); ++f) {
    const std::uint32_t c = chart[result.cut.intake.mesh.source_face[f]];
    const auto [at, added] = chart_of_piece.emplace(result.cut.opened.piece[f], c);
    EXPECT_EQ(at->second, c) << "piece " << result.cut.opened.piece[f] << " holds two charts";
    ++faces_of_piece[result.cut.opened.piece[f]];
  }
  std::map<std::uint32_t, std::vector<std::size_t>> pieces_of_chart;  // their face counts
  for (const auto& [piece, c] : chart_of_piece) pieces_of_chart[c].push_back(faces_of_piece[piece]);
  EXPECT_EQ(pieces_of_chart.size(), 19u);
  EXPECT_EQ(result.cut.opened.pieces.size(), 23u);
  std::size_t tabs = 0;
  for (auto& [c, faces] : pieces_of_chart) {
    std::sort(faces.begin(), faces.end());
    for (std::size_t k = 0; k + 1 < faces.size(); ++k) {  // all but its largest piece
      EXPECT_EQ(faces[k], 1u) << "chart " << c;
      ++tabs;
    }
  }
  EXPECT_EQ(tabs, 4u);
  EXPECT_EQ(count_seams(result.cut.cut, SeamReason::strain) + count_seams(result.cut.cut, SeamReason::overlap), 0u);
  EXPECT_EQ(result.metrics.flipped_triangles, 0u);
  // Without seams_from the sheets are paired by their angles, as before.
  EXPECT_EQ(run_cut_job(soup).intake.mesh.components.size(), 11u);
}

}  // namespace
}  // namespace flatcut
