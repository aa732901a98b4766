#include "core/io/off_reader.h"

#include <gtest/gtest.h>

#include <cmath>

#include "binary_builder.h"
#include "expect_error.h"

namespace flatcut {
namespace {

using testing::BinaryBuilder;
using testing::expect_error;

TEST(OffReader, ReadsAsciiWithCommentsCrlfAndFaceColours) {
  const PolygonSoup soup = read_off("OFF\r\n# tetra\r\n4 2 0\r\n0 0 0\r\n1 0 0\r\n0 1 0\r\n0 0 1\r\n3 0 1 2\r\n3 0 1 3 255 0 0\r\n");
  EXPECT_EQ(soup.vertex_count(), 4u);
  ASSERT_EQ(soup.polygon_count(), 2u);
  EXPECT_EQ(soup.polygon_lines[1], 9u);
  EXPECT_EQ(soup.vertex_lines[3], 7u);
}

TEST(OffReader, ReadsHeaderPrefixesAndCountsOnTheKeywordLine) {
  const PolygonSoup soup = read_off("CNOFF 3 1 0\n0 0 0 0 0 1 1 0 0\n1 0 0 0 0 1 0 1 0\n0 1 0 0 0 1 0 0 1 1\n3 0 1 2\n");
  EXPECT_EQ(soup.positions[1], (Vec3{1, 0, 0}));
  const PolygonSoup homogeneous = read_off("4OFF\n3 1 0\n0 0 0 1\n2 0 0 2\n0 2 0 2\n3 0 1 2\n");
  EXPECT_EQ(homogeneous.positions[1], (Vec3{1, 0, 0}));
}

TEST(OffReader, RefusesBadHeaders) {
  expect_error([] { read_off("OBJ\n"); }, "parse-error", "line 1: not an OFF file");
  expect_error([] { read_off("nOFF\n4\n"); }, "unsupported-format", "n-dimensional");
  expect_error([] { read_off("OFF\n3 x 0\n"); }, "parse-error", "line 2: expected the face count");
  expect_error([] { read_off("OFF\n-3 1 0\n"); }, "parse-error", "negative");
  expect_error([] { read_off(""); }, "parse-error", "empty file");
}

TEST(OffReader, RefusesAMeshBombBeforeAllocating) {
  // The 25- and 40-byte files that make OpenMesh 9.0 throw bad_alloc or spin for minutes.
  expect_error([] { read_off("OFF\n2000000000 2000000000 0\n"); }, "mesh-too-large", "over the limit");
  ReadLimits generous;
  generous.max_vertices = generous.max_faces = 4'000'000'000ull;
  expect_error([&] { read_off("OFF\n2000000000 2000000000 0\n", generous); }, "truncated-file", "only 0 follow");
  expect_error([&] { read_off("OFF\n100000 1 0\n0 0 0\n", generous); }, "truncated-file",
               "declares 100000 vertices");
}

TEST(OffReader, RefusesTruncatedAndMalformedRecords) {
  const std::string head = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  expect_error([&] { read_off("OFF\n3 2 0\n0.0 0.0 0.0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 1\n"); }, "parse-error",
               "line 7: expected a vertex index");
  expect_error([&] { read_off("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n"); }, "parse-error",
               "line 7: unexpected content after the last declared face");
  expect_error([&] { read_off(head + "2 0 1    \n"); }, "parse-error", "line 6: face with 2 vertices");
  expect_error([&] { read_off("OFF\n3 1 0\n0 0 0\n1 0    \n0 1 0\n3 0 1 2\n"); }, "parse-error",
               "line 4: expected a vertex coordinate");
  expect_error([&] { read_off("OFF\n3 1 0\n0 0 0 7\n1 0 0\n0 1 0\n3 0 1 2\n"); }, "parse-error",
               "line 3: unexpected token '7' after a vertex");
  expect_error([&] { read_off(head + "3 0 1 2 1 2 3 4 5\n"); }, "parse-error", "line 6: unexpected token '5'");
  // Long enough to pass the header check, short of the declared records.
  expect_error([&] { read_off("OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n" + std::string(8, '\n')); }, "truncated-file",
               "ends after 1 of 2 faces");
}

std::string binary_triangle(float nan_or_x = 1.0f, std::endian order = std::endian::big) {
  BinaryBuilder off(order, "OFF BINARY\n");
  off.put<std::int32_t>(3).put<std::int32_t>(1).put<std::int32_t>(0);
  off.put(0.0f).put(0.0f).put(0.0f).put(nan_or_x).put(0.0f).put(0.0f).put(0.0f).put(1.0f).put(0.0f);
  off.put<std::int32_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2).put<std::int32_t>(0);
  return off.bytes();
}

TEST(OffReader, ReadsBigEndianBinary) {
  const PolygonSoup soup = read_off(binary_triangle());
  EXPECT_EQ(soup.positions[1], (Vec3{1, 0, 0}));
  EXPECT_EQ(soup.polygon(0)[2], 2);
  EXPECT_TRUE(soup.polygon_lines.empty());
  EXPECT_TRUE(std::isnan(read_off(binary_triangle(NAN)).positions[1][0]));  // the intake names it
}

// pmp-library and others write OFF BINARY little-endian (issue 22: 4,983 vertices read as 1,997,733,888).
TEST(OffReader, ReadsLittleEndianBinaryByTheCountsThatFit) {
  const PolygonSoup soup = read_off(binary_triangle(1.0f, std::endian::little));
  EXPECT_EQ(soup.positions[1], (Vec3{1, 0, 0}));
  EXPECT_EQ(soup.polygon(0)[1], 1);
  // 4,983 vertices and 9,962 faces, little-endian: each count byte-swapped is over a billion.
  BinaryBuilder bunny(std::endian::little, "OFF BINARY\n");
  bunny.put<std::int32_t>(4983).put<std::int32_t>(9962).put<std::int32_t>(0);
  for (int v = 0; v < 4983; ++v) bunny.put(static_cast<float>(v % 83)).put(static_cast<float>(v / 83)).put(0.0f);
  for (int f = 0; f < 9962; ++f) {
    const int a = (f / 2) % 4900;
    bunny.put<std::int32_t>(3).put<std::int32_t>(a).put<std::int32_t>(a + 1).put<std::int32_t>(a + 83).put<std::int32_t>(0);
  }
  const PolygonSoup read = read_off(bunny.bytes());
  EXPECT_EQ(read.positions.size(), 4983u);
  EXPECT_EQ(read.polygon_count(), 9962u);
  // Counts that fit in neither order: both readings are named.
  BinaryBuilder neither(std::endian::big, "OFF BINARY\n");
  neither.put<std::int32_t>(-5).put<std::int32_t>(7).put<std::int32_t>(0).put<std::int32_t>(0);
  expect_error([&] { read_off(neither.bytes()); }, "parse-error",
               "read big-endian (the format's order) as -5 vertices and 7 faces; read little-endian they are");
}

TEST(OffReader, RefusesTruncatedBinary) {
  const std::string full = binary_triangle();
  expect_error([&] { read_off(full.substr(0, full.size() - 6)); }, "truncated-file",
               "need at least 52 bytes, but only 50 follow the header");
  // A quad passes the header check (a face takes at least 16 bytes) and ends inside its own record,
  // in both face layouts (with a colour count, as the format says, and without, as OpenMesh writes).
  BinaryBuilder quad(std::endian::big, full.substr(0, full.size() - 20));
  quad.put<std::int32_t>(4).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
  expect_error([&] { read_off(quad.bytes()); }, "truncated-file",
               "file ends inside a face record at byte 63: needs 20 more bytes, 12 remain");
  expect_error([&] { read_off(full + "x"); }, "parse-error", "1 unexpected bytes");
}

}  // namespace
}  // namespace flatcut
