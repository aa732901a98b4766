#include "core/io/obj_reader.h"

#include <gtest/gtest.h>

#include "expect_error.h"

namespace flatcut {
namespace {

using testing::expect_error;

TEST(ObjReader, ReadsVerticesFacesAndSourceLines) {
  const PolygonSoup soup = read_obj("# cube corner\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1/1 3/2/1 4//3\n");
  ASSERT_EQ(soup.vertex_count(), 4u);
  ASSERT_EQ(soup.polygon_count(), 2u);
  EXPECT_EQ(std::vector<std::int64_t>(soup.polygon(1).begin(), soup.polygon(1).end()),
            (std::vector<std::int64_t>{0, 2, 3}));
  EXPECT_EQ(soup.vertex_lines[0], 2u);
  EXPECT_EQ(soup.polygon_lines[1], 7u);
  EXPECT_EQ(soup.positions[1], (Vec3{1, 0, 0}));
}

// Issue 24: the texture vertex of each corner tells a garment's panels apart (seams_from uv); the o, g
// and usemtl names in force, its groups.
TEST(ObjReader, KeepsEachCornersTextureVertexAndEachFacesGroup) {
  const PolygonSoup soup = read_obj(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
      "f 1 2 3\ng left\nf 1/1 2/2/1 3//1\nusemtl cloth\nf 2/-2 4/-1 3/3\ng left\nf 1 2 4\n");
  EXPECT_EQ(soup.texture_count, 3u);
  EXPECT_EQ(soup.corner_textures, (std::vector<std::int64_t>{-1, -1, -1, 0, 1, -1, 1, 2, 2, -1, -1, -1}));
  EXPECT_EQ(soup.polygon_groups, (std::vector<std::uint32_t>{0, 1, 2, 2}));
  EXPECT_EQ(soup.group_names, (std::vector<std::string>{"//", "/left/", "/left/cloth"}));
  // Without any: both empty; a corner naming a vt the file lacks is read (file_seams refuses it).
  const PolygonSoup plain = read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_TRUE(plain.corner_textures.empty());
  EXPECT_TRUE(plain.polygon_groups.empty());
  EXPECT_EQ(read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/7 2/7 3/7\n").corner_textures, (std::vector<std::int64_t>{6, 6, 6}));
  expect_error([] { read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/0 2/1 3/1\n"); }, "parse-error", "line 5: texture index 0");
  expect_error([] { read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/-2 2/1 3/1\n"); }, "parse-error",
               "line 5: relative texture index -2 reaches before the first vt");
}

TEST(ObjReader, ResolvesNegativeIndicesAgainstTheVerticesAboveTheFace) {
  const PolygonSoup soup = read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 1 1 0\nf -3 -2 -1\n");
  EXPECT_EQ(std::vector<std::int64_t>(soup.polygon(0).begin(), soup.polygon(0).end()),
            (std::vector<std::int64_t>{0, 1, 2}));
  EXPECT_EQ(std::vector<std::int64_t>(soup.polygon(1).begin(), soup.polygon(1).end()),
            (std::vector<std::int64_t>{1, 2, 3}));
  expect_error([] { read_obj("v 0 0 0\nv 1 0 0\nf -1 -2 -3\n"); }, "parse-error", "line 3: relative vertex index -3");
}

TEST(ObjReader, RefusesIndexZero) {
  expect_error([] { read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"); }, "parse-error", "line 4: vertex index 0");
}

TEST(ObjReader, SkipsAttributesMaterialsAndGroupsAndNeverOpensReferencedFiles) {
  const PolygonSoup soup = read_obj(
      "mtllib ../../etc/passwd\nusemtl skin\no body\ng g1\ns 1\nvt 0 0\nvn 0 0 1\nnl 1 2\nl 1 2\n"
      "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(soup.vertex_count(), 3u);
  EXPECT_EQ(soup.polygon_count(), 1u);
}

// Issue 22: a simulator's `vv` lines made the whole file refused at line 2. Statements flatcut does not
// know are skipped and counted by keyword, with their first line.
TEST(ObjReader, SkipsAndCountsStatementsOfOtherTools) {
  const PolygonSoup soup = read_obj(
      "# written by a cloth simulator\nv 0 0 0\nvv 0.1 0 0\nv 1 0 0\nvv 0 0.2 0\nv 0 1 0\nms 3 1.5\n"
      "vt 0 0\nl 1 2\np 3\ncurv 0 1 1 2\nvv 0 0 0\nf 1 2 3\n");
  EXPECT_EQ(soup.vertex_count(), 3u);
  EXPECT_EQ(soup.polygon_count(), 1u);
  ASSERT_EQ(soup.skipped_statements.size(), 6u);
  EXPECT_EQ(soup.skipped_statements[0].keyword, "vv");
  EXPECT_EQ(soup.skipped_statements[0].count, 3u);
  EXPECT_EQ(soup.skipped_statements[0].first_line, 3u);
  EXPECT_EQ(soup.skipped_statements[1].keyword, "ms");
  EXPECT_EQ(soup.skipped_statements[1].first_line, 7u);
  EXPECT_EQ(soup.skipped_statements[5].keyword, "curv");
  // Only malformed v and f lines are errors; a file of nothing but unknown keywords is no OBJ file.
  expect_error([] { read_obj("vv 0 0 0\nv 1 zero 0\n"); }, "parse-error", "line 2: expected a vertex coordinate");
  expect_error([] { read_obj("PK\x03\x04 zipped\nbogus 1 2 3\n"); }, "parse-error", "line 1: not an OBJ file");
  // Garbage with thousands of distinct keywords keeps a bounded report.
  std::string noisy = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  for (int i = 0; i < 5000; ++i) noisy += "k" + std::to_string(i) + " 1\n";
  const PolygonSoup bounded = read_obj(noisy);
  EXPECT_EQ(bounded.skipped_statements.size(), 33u);
  EXPECT_EQ(bounded.skipped_statements.back().keyword, "(other)");
  EXPECT_EQ(bounded.skipped_statements.back().count, 5000u - 32u);
}

TEST(ObjReader, AcceptsCrlfBomAndLineContinuations) {
  const PolygonSoup soup = read_obj("\xEF\xBB\xBFv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 \\\r\n 2 3\r\n");
  EXPECT_EQ(soup.polygon_count(), 1u);
  EXPECT_EQ(soup.polygon(0).size(), 3u);
}

TEST(ObjReader, RefusesMalformedStatementsWithTheirLine) {
  expect_error([] { read_obj("v 1 2\n"); }, "parse-error", "line 1: expected a vertex coordinate");
  expect_error([] { read_obj("v 0 0 0\nv 1 zero 0\n"); }, "parse-error", "line 2: expected a vertex coordinate, found 'zero'");
  expect_error([] { read_obj("v 0 0 0\nv 1 0 0\nf 1 2\n"); }, "parse-error", "line 3: face with 2 vertices");
  expect_error([] { read_obj("v 0 0 0\nf 1 a 3\n"); }, "parse-error", "line 2: expected a vertex index");
  expect_error([] { read_obj("v 1e400 0 0\n"); }, "parse-error", "line 1: a vertex coordinate '1e400' overflows");
  expect_error([] { read_obj("v 0 0 0 1 2 3 4 5\n"); }, "parse-error", "too many numbers");
}

TEST(ObjReader, KeepsHugeIndicesForValidationToName) {
  const PolygonSoup soup = read_obj("v 0 0 0\nf 1 2 4294967298\n");
  EXPECT_EQ(soup.polygon(0)[2], 4294967297);
}

TEST(ObjReader, StopsAtTheCaps) {
  ReadLimits limits;
  limits.max_vertices = 2;
  expect_error([&] { read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\n", limits); }, "mesh-too-large", "over the limit of 2");
  limits = {};
  limits.max_faces = 1;
  expect_error([&] { read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3\n", limits); }, "mesh-too-large", "faces");
  limits = {};
  limits.max_face_vertices = 4;
  expect_error([&] { read_obj("f 1 2 3 4 5\n", limits); }, "mesh-too-large", "corners in one face");
  limits = {};
  limits.max_bytes = 8;
  expect_error([&] { read_obj("v 0 0 0\nv 1 0 0\n", limits); }, "file-too-large", "bytes");
}

}  // namespace
}  // namespace flatcut
